// Sequence folder writer. Text formats: docs/formats.md; the writer: docs/simulator.md.
#include "sim/writer/sequence_writer.h"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/writer/png_encoder.h"
#include "sim/writer/sha256.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace fs = std::filesystem;

namespace {

std::string Fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Fmt(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  vsnprintf(buf, sizeof(buf), format, args);
  va_end(args);
  return buf;
}

std::string Matrix4Row(const Eigen::Matrix4d& m, const char* sep) {
  std::string out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out += Fmt("%s%.9f", (r || c) ? sep : "", m(r, c));
  }
  return out;
}

}  // namespace

void WriterOptions::Check() const {
  Require(queue_capacity >= 1, "writer: queue capacity must be >= 1");
  Require(png_compression >= 0 && png_compression <= 9,
          "writer: PNG compression must be in [0, 9]");
  Require(encoder_threads >= 1 && encoder_threads <= 8,
          "writer: encoder threads must be in [1, 8]");
}

std::string SequenceWriter::ImageName(int64_t t) { return Fmt("%019" PRId64 ".png", t); }

std::string SequenceWriter::TumSeconds(int64_t t) {
  const char* sign = t < 0 ? "-" : "";
  const int64_t a = t < 0 ? -t : t;
  return Fmt("%s%" PRId64 ".%09" PRId64, sign, a / 1000000000, a % 1000000000);
}

SequenceWriter::SequenceWriter(const fs::path& out_dir, const WriterOptions& options)
    : options_(options) {
  options_.Check();
  Require(!out_dir.empty(), "-o: expected an output folder");
  std::error_code ec;
  out_dir_ = fs::absolute(out_dir, ec).lexically_normal();
  if (out_dir_.filename().empty()) out_dir_ = out_dir_.parent_path();
  if (fs::exists(out_dir_, ec)) {
    if (!options_.force) {
      throw InputError(
          out_dir.string() +
          ": the output folder already exists (expected a new path, or --force to replace it)");
    }
    if (!fs::is_directory(out_dir_, ec)) {
      throw InputError(out_dir.string() + ": exists and is not a folder (expected a folder path)");
    }
  }
  const fs::path parent = out_dir_.parent_path();
  if (!fs::exists(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec)
      throw InputError(out_dir.string() + ": cannot create the parent folder (" + ec.message() +
                       ")");
  }
  temp_dir_ =
      parent / ("." + out_dir_.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(temp_dir_, ec);
  if (!fs::create_directory(temp_dir_, ec) || ec) {
    throw InputError(out_dir.string() + ": cannot write the output folder (" +
                     (ec ? ec.message() : std::string("create failed")) + ")");
  }
  for (const char* d : {"mav0/cam0/data", "mav0/imu0", "mav0/state_groundtruth_estimate0"}) {
    fs::create_directories(temp_dir_ / d, ec);
    if (ec) {
      Abort();
      throw InputError(out_dir.string() + ": cannot write the output folder (" + ec.message() +
                       ")");
    }
  }
  for (int i = 0; i < options_.encoder_threads; ++i)
    encoders_.emplace_back([this] { EncoderLoop(); });
}

SequenceWriter::~SequenceWriter() {
  if (!finished_) Abort();
}

void SequenceWriter::EncoderLoop() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      not_empty_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
    }
    not_full_.notify_all();
    timespec c0{}, c1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    std::string hash;
    std::exception_ptr error;
    try {
      std::vector<uchar> png;
      if (options_.fast_png) {
        png = EncodePng(job.image);
      } else if (!cv::imencode(".png", job.image, png,
                               {cv::IMWRITE_PNG_COMPRESSION, options_.png_compression,
                                cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY})) {
        throw std::runtime_error("PNG encoding failed for " + job.rel_path);
      }
      hash = Sha256Hex(png.data(), png.size());
      std::ofstream out(temp_dir_ / job.rel_path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
      if (!out)
        throw InputError((out_dir_ / job.rel_path).string() +
                         ": cannot write the image (disk full?)");
    } catch (...) {
      error = std::current_exception();
    }
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    const double dt = double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
      encode_seconds_ += dt;
      if (error && !error_) error_ = error;
      if (!error) hashes_[job.rel_path] = hash;
    }
    not_full_.notify_all();
  }
}

void SequenceWriter::RethrowEncoderError() {
  std::exception_ptr e;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    e = error_;
  }
  if (e) std::rethrow_exception(e);
}

void SequenceWriter::Enqueue(Job job) {
  Require(!finished_ && !aborted_, "SequenceWriter: already finished or aborted");
  RethrowEncoderError();
  std::unique_lock<std::mutex> lock(mutex_);
  not_full_.wait(lock, [this] { return queue_.size() < options_.queue_capacity || error_; });
  queue_.push_back(std::move(job));
  lock.unlock();
  not_empty_.notify_one();
}

void SequenceWriter::AddImage(int64_t timestamp_ns, const cv::Mat& image) {
  Require(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3),
          "SequenceWriter: expected an 8-bit grey or BGR image");
  Enqueue({"mav0/cam0/data/" + ImageName(timestamp_ns), image});
}

void SequenceWriter::AddDepth(int64_t timestamp_ns, const cv::Mat& depth_m) {
  Require(depth_m.type() == CV_32F, "SequenceWriter: expected CV_32F depth in metres");
  std::error_code ec;
  fs::create_directories(temp_dir_ / "mav0/depth0/data", ec);
  cv::Mat mm;
  depth_m.convertTo(mm, CV_16U, 1000.0);  // saturates beyond 65.535 m
  Enqueue({"mav0/depth0/data/" + ImageName(timestamp_ns), mm});
}

void SequenceWriter::StopEncoders() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  not_empty_.notify_all();
  for (auto& t : encoders_) {
    if (t.joinable()) t.join();
  }
  encoders_.clear();
}

double SequenceWriter::encode_seconds() const {
  std::lock_guard<std::mutex> lock(const_cast<std::mutex&>(mutex_));
  return encode_seconds_;
}

void SequenceWriter::WriteText(const std::string& rel_path, const std::string& content) {
  const fs::path path = temp_dir_ / rel_path;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  std::ofstream out(path, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw InputError((out_dir_ / rel_path).string() + ": cannot write the file");
  hashes_[rel_path] = Sha256Hex(content);
}

void SequenceWriter::Abort() noexcept {
  if (aborted_) return;
  aborted_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
  StopEncoders();
  std::error_code ec;
  if (!finished_ && !temp_dir_.empty()) fs::remove_all(temp_dir_, ec);
}

std::string CameraSensorYaml(const SequenceMeta& m) {
  std::string s;
  s += "# General sensor definitions.\n";
  s += "sensor_type: camera\n";
  s += "comment: abslam simulated pinhole camera (" + m.scenario_name + ")\n\n";
  s += "# Sensor extrinsics wrt. the body-frame.\n";
  s += "T_BS:\n  cols: 4\n  rows: 4\n  data: [" + Matrix4Row(m.body_from_cam.ToMatrix(), ", ") +
       "]\n\n";
  s += "# Camera specific definitions.\n";
  s += Fmt("rate_hz: %d\n", m.fps);
  s += Fmt("resolution: [%d, %d]\n", m.camera.width, m.camera.height);
  s += "camera_model: pinhole\n";
  s += Fmt("intrinsics: [%.9f, %.9f, %.9f, %.9f] #fu, fv, cu, cv\n", m.camera.fx, m.camera.fy,
           m.camera.cx, m.camera.cy);
  s += "distortion_model: radial-tangential\n";
  s += "distortion_coefficients: [0.0, 0.0, 0.0, 0.0]\n";
  return s;
}

std::string CalibYaml(const SequenceMeta& m) {
  const PinholeCamera& c = m.camera;
  std::string s = "%YAML:1.0\n---\n";
  s += "# ORB-SLAM3 settings (File.version 1.0) for an abslam generated sequence.\n";
  s += "File.version: \"1.0\"\n\n";
  s += "Camera.type: \"PinHole\"\n";
  s += Fmt("Camera1.fx: %.9f\nCamera1.fy: %.9f\nCamera1.cx: %.9f\nCamera1.cy: %.9f\n\n", c.fx, c.fy,
           c.cx, c.cy);
  s += Fmt("Camera.width: %d\nCamera.height: %d\n", c.width, c.height);
  s += Fmt("Camera.fps: %d\n", m.fps);
  s += "# Colour order of 3-channel images: 0 = BGR (images here are grey or BGR).\n";
  s += "Camera.RGB: 0\n\n";
  s += Fmt("ORBextractor.nFeatures: %d\n", c.width >= 1200 ? 2000 : 1000);
  s += "ORBextractor.scaleFactor: 1.2\nORBextractor.nLevels: 8\n";
  s += "ORBextractor.iniThFAST: 20\nORBextractor.minThFAST: 7\n\n";
  s += "# Body (IMU) from camera, and the IMU noise the sequence was generated with";
  s += m.imu_noise.enabled ? ".\n" : " (noise off: nominal EuRoC-like values).\n";
  s += "IMU.T_b_c1: !!opencv-matrix\n  rows: 4\n  cols: 4\n  dt: f\n  data: [" +
       Matrix4Row(m.body_from_cam.ToMatrix(), ", ") + "]\n";
  s += Fmt("IMU.NoiseGyro: %.9g\nIMU.NoiseAcc: %.9g\nIMU.GyroWalk: %.9g\nIMU.AccWalk: %.9g\n",
           m.imu_noise.gyro_noise_density, m.imu_noise.accel_noise_density,
           m.imu_noise.gyro_random_walk, m.imu_noise.accel_random_walk);
  s += Fmt("IMU.Frequency: %d.0\n\n", m.imu_rate_hz);
  s += "Viewer.KeyFrameSize: 0.05\nViewer.KeyFrameLineWidth: 1.0\nViewer.GraphLineWidth: 0.9\n";
  s += "Viewer.PointSize: 2.0\nViewer.CameraSize: 0.08\nViewer.CameraLineWidth: 3.0\n";
  s += "Viewer.ViewpointX: 0.0\nViewer.ViewpointY: -0.7\nViewer.ViewpointZ: "
       "-1.8\nViewer.ViewpointF: 500.0\n";
  return s;
}

std::string ImuCsv(const SequenceMeta& m) {
  std::string imu_csv =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  for (const ImuSample& s : m.imu) {
    imu_csv += Fmt("%" PRId64 ",%.12f,%.12f,%.12f,%.12f,%.12f,%.12f\n", s.timestamp_ns, s.gyro.x(),
                   s.gyro.y(), s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z());
  }
  return imu_csv;
}

std::string BodyGroundTruthCsv(const SequenceMeta& m) {
  std::string gt_csv =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], "
      "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y "
      "[rad s^-1], "
      "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  for (const BodyGroundTruth& g : m.body_gt) {
    const Eigen::Quaterniond& q = g.world_from_body.rotation;
    const Eigen::Vector3d& p = g.world_from_body.translation;
    gt_csv += Fmt("%" PRId64 ",%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f,", g.timestamp_ns, p.x(),
                  p.y(), p.z(), q.w(), q.x(), q.y(), q.z()) +
              Fmt("%.9f,%.9f,%.9f,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", g.velocity_world.x(),
                  g.velocity_world.y(), g.velocity_world.z(), g.gyro_bias.x(), g.gyro_bias.y(),
                  g.gyro_bias.z(), g.accel_bias.x(), g.accel_bias.y(), g.accel_bias.z());
  }
  return gt_csv;
}

std::string ImuSensorYaml(const SequenceMeta& m) {
  std::string imu_yaml =
      "# General sensor definitions.\nsensor_type: imu\ncomment: abslam simulated IMU (";
  imu_yaml += m.imu_noise.enabled ? "white noise and bias random walk applied"
                                  : "noise-free; densities nominal";
  imu_yaml +=
      ")\n\n# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  rows: 4\n  data: [" +
      Matrix4Row(Eigen::Matrix4d::Identity(), ", ") + "]\n";
  imu_yaml += Fmt("rate_hz: %d\n\n", m.imu_rate_hz);
  imu_yaml += Fmt("gyroscope_noise_density: %.9g\ngyroscope_random_walk: %.9g\n",
                  m.imu_noise.gyro_noise_density, m.imu_noise.gyro_random_walk);
  imu_yaml += Fmt("accelerometer_noise_density: %.9g\naccelerometer_random_walk: %.9g\n",
                  m.imu_noise.accel_noise_density, m.imu_noise.accel_random_walk);
  return imu_yaml;
}

void SequenceWriter::Finish(const SequenceMeta& m) {
  Require(!finished_ && !aborted_, "SequenceWriter: already finished or aborted");
  StopEncoders();
  RethrowEncoderError();
  std::string cam_csv = "#timestamp [ns],filename\n", rgb, times, gt,
              depth_csv = "#timestamp [ns],filename\n";
  rgb = "# color images\n# file: 'abslam generate " + m.scenario_name + "'\n# timestamp filename\n";
  gt = "# timestamp tx ty tz qx qy qz qw (T_world_camera, camera optical frame)\n";
  for (const CameraSample& f : m.frames) {
    const std::string name = ImageName(f.timestamp_ns);
    Require(hashes_.count("mav0/cam0/data/" + name) == 1,
            "SequenceWriter: frame without an image: " + name);
    cam_csv += Fmt("%" PRId64 ",", f.timestamp_ns) + name + "\n";
    depth_csv += Fmt("%" PRId64 ",", f.timestamp_ns) + name + "\n";
    rgb += TumSeconds(f.timestamp_ns) + " mav0/cam0/data/" + name + "\n";
    times += name.substr(0, name.size() - 4) + "\n";
    const Eigen::Quaterniond& q = f.world_from_cam.rotation;
    const Eigen::Vector3d& t = f.world_from_cam.translation;
    gt += TumSeconds(f.timestamp_ns) + Fmt(" %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t.x(), t.y(),
                                           t.z(), q.x(), q.y(), q.z(), q.w());
  }
  WriteText("mav0/cam0/data.csv", cam_csv);
  WriteText("mav0/cam0/sensor.yaml", CameraSensorYaml(m));
  WriteText("mav0/imu0/data.csv", ImuCsv(m));
  WriteText("mav0/imu0/sensor.yaml", ImuSensorYaml(m));
  WriteText("mav0/state_groundtruth_estimate0/data.csv", BodyGroundTruthCsv(m));
  WriteText("mav0/state_groundtruth_estimate0/sensor.yaml",
            "# General sensor definitions.\nsensor_type: visual-inertial\ncomment: exact simulator "
            "ground truth of "
            "the body (IMU) frame\n\n# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  "
            "rows: 4\n  data: [" +
                Matrix4Row(Eigen::Matrix4d::Identity(), ", ") + "]\n");
  if (m.has_depth) WriteText("mav0/depth0/data.csv", depth_csv);
  WriteText("rgb.txt", rgb);
  WriteText("timestamps_ns.txt", times);
  WriteText("groundtruth.txt", gt);
  WriteText("calib.yaml", CalibYaml(m));
  WriteText("scenario.yaml", m.scenario_yaml);

  nlohmann::json j;
  j["generator"] = m.generator;
  j["scenario"] = m.scenario_name;
  j["seed"] = m.seed;
  j["frames"] = m.frames.size();
  j["imu_samples"] = m.imu.size();
  j["physics_hz"] = m.physics_hz;
  j["path_length_m"] = std::round(m.path_length_m * 1e6) / 1e6;
  j["simulated_s"] = std::round(m.simulated_s * 1e9) / 1e9;
  j["timestamps"] = "int64 ns from the start of recording; frame timestamp = mid-exposure";
  j["camera"] = {{"width", m.camera.width},
                 {"height", m.camera.height},
                 {"fx", m.camera.fx},
                 {"fy", m.camera.fy},
                 {"cx", m.camera.cx},
                 {"cy", m.camera.cy},
                 {"fps", m.fps}};
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [path, hash] : hashes_) files[path] = hash;
  j["files"] = files;
  WriteText("manifest.json", j.dump(2) + "\n");

  std::error_code ec;
  fs::path old;
  if (fs::exists(out_dir_, ec)) {  // --force: move the old folder aside, then drop it
    old = out_dir_.parent_path() /
          ("." + out_dir_.filename().string() + ".old-" + std::to_string(::getpid()));
    fs::rename(out_dir_, old, ec);
    if (ec)
      throw InputError(out_dir_.string() + ": cannot replace the existing folder (" + ec.message() +
                       ")");
  }
  fs::rename(temp_dir_, out_dir_, ec);
  if (ec)
    throw InputError(out_dir_.string() + ": cannot move the finished sequence into place (" +
                     ec.message() + ")");
  finished_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace abslam::sim
