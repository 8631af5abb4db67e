#include "tools/suite/system_inputs.h"

#include <fmt/printf.h>

#include <cinttypes>

#include "slam/io/sequence.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam::suite {
namespace fs = std::filesystem;

namespace {

// 19-digit zero-padded ns: the names of this project's images, and ORB-SLAM3's times file lines.
std::string Ns19(int64_t ns) { return fmt::sprintf("%019" PRId64, ns); }

void Link(const fs::path& target, const fs::path& link) {
  std::error_code ec;
  fs::remove(link, ec);
  fs::create_symlink(target, link);
}

}  // namespace

std::vector<double> SequenceView::TimesSeconds() const {
  std::vector<double> t;
  for (int64_t ns : timestamps_ns) t.push_back(static_cast<double>(ns) * 1e-9);
  return t;
}

SequenceView ReadSequenceView(const fs::path& dir) {
  const Sequence seq = OpenSequence(dir);
  SequenceView v;
  v.dir = fs::absolute(dir).lexically_normal();
  v.layout = seq.layout;
  v.camera = seq.camera;
  v.fps = seq.fps;
  for (const auto& f : seq.frames) {
    v.timestamps_ns.push_back(f.timestamp_ns);
    v.images.push_back(fs::absolute(f.image_path).lexically_normal());
  }
  return v;
}

std::string OrbSlam3SettingsText(const PinholeCamera& c, double fps) {
  std::string s =
      "%YAML:1.0\n---\n# ORB-SLAM3 settings (File.version 1.0) written by abslam suite\n";
  const bool fisheye = c.model == DistortionModel::kEquidistant;
  s += "File.version: \"1.0\"\n\n";
  s += fisheye ? "Camera.type: \"KannalaBrandt8\"\n" : "Camera.type: \"PinHole\"\n";
  s += fmt::sprintf("Camera1.fx: %.9f\nCamera1.fy: %.9f\nCamera1.cx: %.9f\nCamera1.cy: %.9f\n",
                    c.fx, c.fy, c.cx, c.cy);
  if (fisheye) {
    s += fmt::sprintf("Camera1.k1: %.9f\nCamera1.k2: %.9f\nCamera1.k3: %.9f\nCamera1.k4: %.9f\n",
                      c.dist[0], c.dist[1], c.dist[2], c.dist[3]);
  } else {
    s += fmt::sprintf("Camera1.k1: %.9f\nCamera1.k2: %.9f\nCamera1.p1: %.9f\nCamera1.p2: %.9f\n",
                      c.dist[0], c.dist[1], c.dist[2], c.dist[3]);
    if (c.dist[4] != 0) s += fmt::sprintf("Camera1.k3: %.9f\n", c.dist[4]);
  }
  s += fmt::sprintf("\nCamera.width: %d\nCamera.height: %d\nCamera.fps: %d\nCamera.RGB: 0\n\n",
                    c.width, c.height, static_cast<int>(fps + 0.5));
  s += fmt::sprintf("ORBextractor.nFeatures: %d\n", c.width >= 1200 ? 2000 : 1000);
  s += "ORBextractor.scaleFactor: 1.2\nORBextractor.nLevels: 8\n";
  s += "ORBextractor.iniThFAST: 20\nORBextractor.minThFAST: 7\n\n";
  s += "Viewer.KeyFrameSize: 0.05\nViewer.KeyFrameLineWidth: 1.0\nViewer.GraphLineWidth: 0.9\n";
  s += "Viewer.PointSize: 2.0\nViewer.CameraSize: 0.08\nViewer.CameraLineWidth: 3.0\n";
  s += "Viewer.ViewpointX: 0.0\nViewer.ViewpointY: -0.7\nViewer.ViewpointZ: -1.8\n";
  s += "Viewer.ViewpointF: 500.0\n";
  return s;
}

std::string DsoCameraText(const PinholeCamera& c) {
  std::string s;
  if (c.HasDistortion() && c.model == DistortionModel::kEquidistant) {
    s = fmt::sprintf("EquiDistant %.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", c.fx, c.fy, c.cx,
                     c.cy, c.dist[0], c.dist[1], c.dist[2], c.dist[3]);
  } else if (c.HasDistortion()) {
    s = fmt::sprintf("RadTan %.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", c.fx, c.fy, c.cx, c.cy,
                     c.dist[0], c.dist[1], c.dist[2], c.dist[3]);
  } else {
    s = fmt::sprintf("Pinhole %.9f %.9f %.9f %.9f 0\n", c.fx, c.fy, c.cx, c.cy);
  }
  s += fmt::sprintf("%d %d\nnone\n%d %d\n", c.width, c.height, c.width, c.height);
  return s;
}

PlaceholderValues PrepareRunInputs(const SystemSpec& system, const SequenceView& seq,
                                   const fs::path& out_dir_in, int seed, int repeat) {
  const fs::path out_dir = fs::absolute(out_dir_in).lexically_normal();
  fs::create_directories(out_dir);
  PlaceholderValues v;
  v["seq_dir"] = seq.dir.string();
  v["out_dir"] = out_dir.string();
  v["seed"] = std::to_string(seed);
  v["repeat"] = std::to_string(repeat);
  v["images_dir"] = seq.images.empty() ? seq.dir.string() : seq.images[0].parent_path().string();
  // ORB-SLAM3's times file: one ns stamp per line, the image name without ".png".
  if (fs::is_regular_file(seq.dir / "timestamps_ns.txt")) {
    v["times_file"] = (seq.dir / "timestamps_ns.txt").string();
  } else {
    std::string times;
    for (int64_t ns : seq.timestamps_ns) times += Ns19(ns) + "\n";
    WriteFileAtomic(out_dir / "times_ns.txt", times);
    v["times_file"] = (out_dir / "times_ns.txt").string();
  }
  if (fs::is_regular_file(seq.dir / "rgb.txt")) {
    v["rgb_txt"] = (seq.dir / "rgb.txt").string();
  } else {
    std::string rgb = "# timestamp filename\n";
    for (size_t i = 0; i < seq.images.size(); ++i) {
      rgb += fmt::sprintf("%.9f ", static_cast<double>(seq.timestamps_ns[i]) * 1e-9) +
             seq.images[i].string() + "\n";
    }
    WriteFileAtomic(out_dir / "rgb.txt", rgb);
    v["rgb_txt"] = (out_dir / "rgb.txt").string();
  }
  // An EuRoC-shaped folder (mav0/cam0/data/<ns>.png): the sequence itself, or links to its images
  // named by the times file's stamps.
  if (fs::is_directory(seq.dir / "mav0" / "cam0" / "data")) {
    v["euroc_dir"] = seq.dir.string();
  } else {
    const fs::path data = out_dir / "euroc" / "mav0" / "cam0" / "data";
    fs::create_directories(data);
    std::string csv = "#timestamp [ns],filename\n";
    for (size_t i = 0; i < seq.images.size(); ++i) {
      const std::string name = Ns19(seq.timestamps_ns[i]) + seq.images[i].extension().string();
      Link(seq.images[i], data / name);
      csv += Ns19(seq.timestamps_ns[i]) + "," + name + "\n";
    }
    WriteFileAtomic(out_dir / "euroc" / "mav0" / "cam0" / "data.csv", csv);
    v["euroc_dir"] = (out_dir / "euroc").string();
  }
  if (system.calibration == CalibrationFormat::kDso) {
    // DSO reads camera.txt and, beside the image folder, times.txt ("id timestamp_s").
    const fs::path dso = out_dir / "dso";
    const fs::path images = dso / "images";
    fs::create_directories(images);
    std::string times;
    for (size_t i = 0; i < seq.images.size(); ++i) {
      const std::string id = fmt::sprintf("%06zu", i);
      Link(seq.images[i], images / (id + seq.images[i].extension().string()));
      times += id + fmt::sprintf(" %.9f\n", static_cast<double>(seq.timestamps_ns[i]) * 1e-9);
    }
    WriteFileAtomic(dso / "times.txt", times);
    WriteFileAtomic(dso / "camera.txt", DsoCameraText(seq.camera));
    v["calib"] = (dso / "camera.txt").string();
    v["images_dir"] = images.string();
  } else if (fs::is_regular_file(seq.dir / "calib.yaml") && seq.layout == "euroc") {
    v["calib"] = (seq.dir / "calib.yaml").string();
  } else {
    WriteFileAtomic(out_dir / "calib.yaml", OrbSlam3SettingsText(seq.camera, seq.fps));
    v["calib"] = (out_dir / "calib.yaml").string();
  }
  return v;
}

}  // namespace abslam::suite
