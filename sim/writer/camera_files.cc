// Camera model files of a sequence folder (formats: docs/formats.md, docs/camera.md).
#include "sim/writer/camera_files.h"

#include <cinttypes>
#include <cstdio>
#include <stdexcept>

namespace abslam::sim {
namespace {

std::string Line(const char* fmt, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

std::string CalibCameraType(const SequenceMeta& m) {
  return m.lens == LensType::kEquidistant ? "Camera.type: \"KannalaBrandt8\"\n"
                                          : "Camera.type: \"PinHole\"\n";
}

std::string CalibDistortion(const SequenceMeta& m) {
  std::string s;
  if (m.lens == LensType::kRadialTangential) {
    const auto& d = m.camera.dist;
    s += Line("Camera1.k1: %.12g\n", d[0]) + Line("Camera1.k2: %.12g\n", d[1]);
    s += Line("Camera1.p1: %.12g\n", d[2]) + Line("Camera1.p2: %.12g\n", d[3]);
    s += Line("Camera1.k3: %.12g\n", d[4]);
  } else if (m.lens == LensType::kEquidistant) {
    for (int i = 0; i < 4; ++i) {
      const std::string key = "Camera1.k" + std::to_string(i + 1) + ": %.12g\n";
      s += Line(key.c_str(), m.lens_coeffs[size_t(i)]);
    }
  }
  return s;
}

std::string CameraSensorDistortion(const SequenceMeta& m) {
  if (m.lens == LensType::kEquidistant) {
    const auto& k = m.lens_coeffs;
    return "distortion_model: equidistant\n" + Line("distortion_coefficients: [%.12g, ", k[0]) +
           Line("%.12g, ", k[1]) + Line("%.12g, ", k[2]) + Line("%.12g]\n", k[3]);
  }
  if (m.lens == LensType::kRadialTangential) {
    // EuRoC's radtan has four coefficients; k3 is written beside them when it is not zero.
    const auto& d = m.camera.dist;
    std::string s = "distortion_model: radial-tangential\n" +
                    Line("distortion_coefficients: [%.12g, ", d[0]) + Line("%.12g, ", d[1]) +
                    Line("%.12g, ", d[2]) + Line("%.12g]\n", d[3]);
    if (d[4] != 0.0) s += Line("distortion_k3: %.12g\n", d[4]);
    return s;
  }
  return "distortion_model: radial-tangential\ndistortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n";
}

std::string ExposureCsv(const SequenceMeta& m) {
  std::string s = "#timestamp [ns],exposure [ns],gain\n";
  for (size_t i = 0; i < m.exposures.size() && i < m.frames.size(); ++i) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%" PRId64 ",%" PRId64 ",%.6f\n", m.frames[i].timestamp_ns,
                  int64_t(std::llround(m.exposures[i].exposure_ms * 1e6)), m.exposures[i].gain);
    s += buf;
  }
  return s;
}

std::string DsoTimesTxt(const SequenceMeta& m) {
  std::string s;
  for (size_t i = 0; i < m.exposures.size() && i < m.frames.size(); ++i) {
    const int64_t ns = m.frames[i].timestamp_ns;
    const std::string name = SequenceWriter::ImageName(ns);
    s += name.substr(0, name.size() - 4) + " " + SequenceWriter::TumSeconds(ns) +
         Line(" %.6f\n", m.exposures[i].exposure_ms);
  }
  return s;
}

std::vector<std::pair<std::string, std::string>> CameraModelFiles(const SequenceMeta& m) {
  std::vector<std::pair<std::string, std::string>> files;
  if (!m.exposures.empty()) {
    if (m.exposures.size() != m.frames.size())
      throw std::logic_error("CameraModelFiles: expected one exposure per frame");
    files.emplace_back("mav0/cam0/exposure.csv", ExposureCsv(m));
    files.emplace_back("times.txt", DsoTimesTxt(m));
  }
  if (!m.pcalib_txt.empty()) files.emplace_back("pcalib.txt", m.pcalib_txt);
  if (!m.vignette_png.empty())
    files.emplace_back("vignette.png", std::string(m.vignette_png.begin(), m.vignette_png.end()));
  return files;
}

}  // namespace abslam::sim
