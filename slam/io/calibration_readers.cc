#include "slam/io/calibration_readers.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "slam/io/text_util.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam {
namespace fs = std::filesystem;

namespace {

constexpr double kMaxImageSide = 100000;

std::vector<double> NumberList(const YAML::Node& root, const std::string& key, size_t min_size,
                               size_t max_size, const fs::path& path) {
  const YAML::Node node = root[key];
  if (!node) throw InputError(path.string() + ": " + key + ": missing");
  if (!node.IsSequence() || node.size() < min_size || node.size() > max_size) {
    throw InputError(path.string() + ": " + key + ": expected a list of " +
                     std::to_string(min_size) + (min_size == max_size ? "" : "+") + " numbers");
  }
  std::vector<double> values;
  for (const YAML::Node& item : node) {
    double v = 0;
    try {
      v = item.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(path.string() + ": " + key + ": expected numbers");
    }
    if (!std::isfinite(v))
      throw InputError(path.string() + ": " + key + ": expected finite numbers");
    values.push_back(v);
  }
  return values;
}

}  // namespace

SensorYaml ReadEurocSensorYaml(const fs::path& path) {
  std::string text = ReadFileToString(path);
  // OpenCV-written files open with "%YAML:1.0", which is not a YAML 1.2 directive.
  if (text.rfind("%YAML:", 0) == 0) text.insert(0, "#");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ": malformed YAML (" + e.what() + ")");
  }
  if (!root.IsMap()) throw InputError(path.string() + ": expected a YAML mapping");
  SensorYaml sensor;
  try {
    if (root["camera_model"] && root["camera_model"].as<std::string>() != "pinhole") {
      throw InputError(path.string() + ": camera_model: only 'pinhole' is supported");
    }
    const std::vector<double> k = NumberList(root, "intrinsics", 4, 4, path);
    sensor.camera.fx = k[0];
    sensor.camera.fy = k[1];
    sensor.camera.cx = k[2];
    sensor.camera.cy = k[3];
    if (root["resolution"]) {
      const std::vector<double> size = NumberList(root, "resolution", 2, 2, path);
      for (double v : size) {
        if (v < 1 || v > kMaxImageSide || v != std::floor(v)) {
          throw InputError(path.string() + ": resolution: expected two positive integers");
        }
      }
      sensor.camera.width = static_cast<int>(size[0]);
      sensor.camera.height = static_cast<int>(size[1]);
    }
    if (root["rate_hz"]) {
      const double rate = root["rate_hz"].as<double>();
      if (!std::isfinite(rate) || rate <= 0) {
        throw InputError(path.string() + ": rate_hz: expected a positive number");
      }
      sensor.rate_hz = rate;
    }
    const std::string model =
        root["distortion_model"] ? root["distortion_model"].as<std::string>() : "none";
    if (model == "radial-tangential" || model == "radtan" || model == "plumb_bob") {
      const std::vector<double> d = NumberList(root, "distortion_coefficients", 4, 5, path);
      for (size_t i = 0; i < d.size(); ++i) sensor.camera.dist[i] = d[i];
    } else if (model == "equidistant" || model == "fisheye") {
      const std::vector<double> d = NumberList(root, "distortion_coefficients", 4, 4, path);
      sensor.camera.model = DistortionModel::kEquidistant;
      for (size_t i = 0; i < d.size(); ++i) sensor.camera.dist[i] = d[i];
    } else if (model != "none") {
      throw InputError(path.string() + ": distortion_model: '" + model +
                       "' is not supported (expected radial-tangential or equidistant)");
    }
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ": unexpected value (" + e.what() + ")");
  }
  if (sensor.camera.fx <= 0 || sensor.camera.fy <= 0) {
    throw InputError(path.string() + ": intrinsics: focal lengths must be > 0");
  }
  return sensor;
}

PinholeCamera ReadCameraTxt(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  for (const NumberedLine& line : ReadLines(path)) {
    std::vector<std::string> fields = SplitWhitespace(line.text);
    if (!fields.empty()) rows.push_back(fields);
  }
  if (rows.size() < 2) throw InputError(path.string() + ": expected intrinsics and size lines");
  std::vector<std::string> first = rows[0];
  if (!first.empty() && !ParseDouble(first[0])) first.erase(first.begin());  // model word
  std::vector<double> k;
  for (const std::string& f : first) {
    const std::optional<double> v = ParseDouble(f);
    if (!v) throw InputError(path.string() + ":1: expected numbers, got '" + f + "'");
    k.push_back(*v);
  }
  if (k.size() != 5 && k.size() != 8 && k.size() != 4) {
    throw InputError(path.string() + ":1: expected fx fy cx cy and 0 or k1 k2 p1 p2");
  }
  const std::optional<int64_t> width = rows[1].size() == 2 ? ParseInt64(rows[1][0]) : std::nullopt;
  const std::optional<int64_t> height = rows[1].size() == 2 ? ParseInt64(rows[1][1]) : std::nullopt;
  if (!width || !height || *width <= 0 || *height <= 0 || *width > kMaxImageSide ||
      *height > kMaxImageSide) {
    throw InputError(path.string() + ":2: expected 'width height'");
  }
  PinholeCamera camera;
  camera.width = static_cast<int>(*width);
  camera.height = static_cast<int>(*height);
  camera.fx = k[0];
  camera.fy = k[1];
  camera.cx = k[2];
  camera.cy = k[3];
  if (camera.cx < 1 && camera.cy < 1) {
    camera.fx *= camera.width;
    camera.fy *= camera.height;
    camera.cx = camera.cx * camera.width - 0.5;
    camera.cy = camera.cy * camera.height - 0.5;
  }
  if (k.size() == 8) {
    for (int i = 0; i < 4; ++i) camera.dist[i] = k[4 + i];
  }
  if (!(camera.fx > 0) || !(camera.fy > 0)) {
    throw InputError(path.string() + ":1: focal lengths must be > 0");
  }
  return camera;
}

PinholeCamera ReadKittiCalib(const fs::path& path) {
  for (const NumberedLine& line : ReadLines(path)) {
    std::vector<std::string> fields = SplitWhitespace(line.text);
    if (fields.empty() || fields[0] != "P0:") continue;
    if (fields.size() != 13) {
      throw InputError(path.string() + ":" + std::to_string(line.number) + ": P0 needs 12 numbers");
    }
    double p[12];
    for (int i = 0; i < 12; ++i) {
      const std::optional<double> v = ParseDouble(fields[i + 1]);
      if (!v) {
        throw InputError(path.string() + ":" + std::to_string(line.number) + ": '" + fields[i + 1] +
                         "' is not a number");
      }
      p[i] = *v;
    }
    PinholeCamera camera;
    camera.fx = p[0];
    camera.cx = p[2];
    camera.fy = p[5];
    camera.cy = p[6];
    if (camera.fx <= 0 || camera.fy <= 0) {
      throw InputError(path.string() + ":" + std::to_string(line.number) +
                       ": P0 focal lengths must be > 0");
    }
    return camera;
  }
  throw InputError(path.string() + ": no 'P0:' line (missing calibration of image_0)");
}

}  // namespace abslam
