#include "fuzz/fuzz_entry.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/scenario/scenario.h"
#include "slam/eval/trajectory.h"
#include "slam/io/calibration_readers.h"
#include "slam/io/sequence.h"
#include "slam/io/settings.h"
#include "slam/util/error.h"
#include "tools/suite/suite.h"

namespace abslam::fuzz {
namespace {

namespace fs = std::filesystem;

std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// One scratch folder per process, removed at exit. Every path the targets write is inside it,
// and report/shard folders sit at the same depth so that no "../" in a job id can reach out.
const fs::path& Scratch() {
  static const fs::path dir = [] {
    std::string templ = (fs::temp_directory_path() / "abslam-fuzz-XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(Scratch(), ec);
    });
    return fs::path(templ);
  }();
  return dir;
}

void WriteBytes(const fs::path& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// Runs `fn`; an InputError is the expected answer to bad input. Anything else propagates.
template <typename Fn>
int Expect(Fn fn) {
  QuietLogging();
  try {
    fn();
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace

void QuietLogging() {
  static const bool done = [] {
    spdlog::set_level(spdlog::level::off);
    cv::setNumThreads(0);
    return true;
  }();
  (void)done;
}

int FuzzScenario(const uint8_t* data, size_t size) {
  return Expect([&] { (void)sim::ParseScenario(Text(data, size), "fuzz.yaml"); });
}

int FuzzTumTrajectory(const uint8_t* data, size_t size) {
  return Expect([&] {
    const eval::Trajectory t = eval::ParseTumTrajectory(Text(data, size), "fuzz.txt");
    (void)eval::PathLength(t);
  });
}

int FuzzSettingsYaml(const uint8_t* data, size_t size) {
  return Expect([&] {
    const fs::path file = Scratch() / "settings.yaml";
    WriteBytes(file, data, size);
    const Settings settings = LoadSettings(file);
    OrbExtractorOptions extractor;
    settings.ApplyTo(&extractor);
    Sequence seq;
    seq.camera.width = 64;
    seq.camera.height = 48;
    settings.ApplyTo(&seq);
  });
}

int FuzzEurocSensorYaml(const uint8_t* data, size_t size) {
  return Expect([&] {
    const fs::path file = Scratch() / "sensor.yaml";
    WriteBytes(file, data, size);
    (void)ReadEurocSensorYaml(file);
  });
}

int FuzzKittiCalib(const uint8_t* data, size_t size) {
  const fs::path root = Scratch() / "kitti";
  static const bool made = [&] {
    fs::create_directories(root / "image_0");
    std::ofstream(root / "times.txt") << "0.000000\n0.100000\n";
    const cv::Mat image(8, 12, CV_8UC1, cv::Scalar(90));
    cv::imwrite((root / "image_0" / "000000.png").string(), image);
    cv::imwrite((root / "image_0" / "000001.png").string(), image);
    return true;
  }();
  (void)made;
  return Expect([&] {
    WriteBytes(root / "calib.txt", data, size);
    (void)OpenSequence(root);
  });
}

int FuzzResultsJson(const uint8_t* data, size_t size) {
  const fs::path shard = Scratch() / "shard";
  const fs::path report = Scratch() / "report";
  std::error_code ec;
  fs::remove_all(report, ec);
  fs::create_directories(shard);
  WriteBytes(shard / "results.json", data, size);
  suite::MergeOptions options;
  options.shard_dirs = {shard};
  options.report_dir = report;
  return Expect([&] { (void)suite::MergeReports(options); });
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {
      {"scenario", FuzzScenario},          {"tum_trajectory", FuzzTumTrajectory},
      {"settings_yaml", FuzzSettingsYaml}, {"euroc_sensor_yaml", FuzzEurocSensorYaml},
      {"kitti_calib", FuzzKittiCalib},     {"results_json", FuzzResultsJson},
  };
  return targets;
}

}  // namespace abslam::fuzz
