#include "slam/io/sequence.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "slam/io/calibration_readers.h"
#include "slam/io/settings.h"
#include "slam/io/text_util.h"
#include "slam/util/error.h"

namespace abslam {
namespace fs = std::filesystem;

namespace {

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}
bool IsDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

std::string Where(const fs::path& file, int line) {
  return file.string() + ":" + std::to_string(line);
}

// One index row before the order check.
struct Row {
  int line = 0;
  int64_t timestamp_ns = 0;
  fs::path image;
};

std::string NotAfter(int64_t timestamp_ns, int64_t previous_ns) {
  return "timestamp " + FormatSeconds(timestamp_ns) + " s is not after the previous one (" +
         FormatSeconds(previous_ns) + " s)";
}

// Keeps the rows in strictly increasing timestamp order. At an inversion (row i not after the
// kept row before it) the reader leaves out row i when the row after it continues the order
// from the kept one, else the kept predecessor when row i continues the order from the row
// before that; the left-out row goes to `skipped` with a warning. An inversion that neither
// repairs, or one within kIsolationRows rows of the previous one, is not isolated: InputError
// naming the first inverted line of the file.
std::vector<SequenceFrame> OrderedFrames(const fs::path& index, std::vector<Row> rows,
                                         std::vector<SkippedRow>* skipped) {
  std::vector<Row> kept;
  std::vector<SkippedRow> left_out;
  int first_bad_line = 0;
  std::string first_bad_what;
  int last_inversion = -kIsolationRows - 1;  // index into rows
  bool fatal = false;
  for (size_t i = 0; i < rows.size() && !fatal; ++i) {
    const Row& row = rows[i];
    if (kept.empty() || row.timestamp_ns > kept.back().timestamp_ns) {
      kept.push_back(row);
      continue;
    }
    const std::string what = NotAfter(row.timestamp_ns, kept.back().timestamp_ns);
    if (first_bad_line == 0) {
      first_bad_line = row.line;
      first_bad_what = what;
    }
    const bool isolated = static_cast<int>(i) - last_inversion > kIsolationRows;
    last_inversion = static_cast<int>(i);
    const bool next_continues =
        i + 1 == rows.size() || rows[i + 1].timestamp_ns > kept.back().timestamp_ns;
    // Leaving out the kept predecessor instead: this row continues from the one before it and
    // the next row continues from this one.
    const bool prev_is_outlier =
        !next_continues &&  // so row i + 1 exists
        (kept.size() < 2 || row.timestamp_ns > kept[kept.size() - 2].timestamp_ns) &&
        rows[i + 1].timestamp_ns > row.timestamp_ns;
    if (!isolated || !(next_continues || prev_is_outlier)) {
      fatal = true;
    } else if (next_continues) {
      left_out.push_back({index, row.line, row.timestamp_ns, row.image, what});
    } else {
      const Row& prev = kept.back();
      left_out.push_back({index, prev.line, prev.timestamp_ns, prev.image,
                          "timestamp " + FormatSeconds(prev.timestamp_ns) +
                              " s is after the next one (" + FormatSeconds(row.timestamp_ns) +
                              " s)"});
      kept.back() = row;
    }
  }
  if (fatal) {
    throw InputError(Where(index, first_bad_line) + ": " + first_bad_what +
                     ": timestamps must increase (only an isolated out-of-order row is skipped)");
  }
  for (const SkippedRow& s : left_out) {
    spdlog::warn("{}: {}; frame {} skipped (out of order)", Where(s.index, s.line), s.reason,
                 s.image_path.filename().string());
    skipped->push_back(s);
  }
  std::vector<SequenceFrame> frames;
  frames.reserve(kept.size());
  for (Row& row : kept) frames.push_back({row.timestamp_ns, std::move(row.image)});
  return frames;
}

void RequireFrames(const fs::path& index, const std::vector<SequenceFrame>& frames) {
  if (frames.empty()) throw InputError("'" + index.string() + "': no frames listed");
}

// EuRoC mav0/cam0/data.csv: "#timestamp [ns],filename", then "<ns>,<file>" rows.
std::vector<SequenceFrame> ReadEurocIndex(const fs::path& csv, const fs::path& image_dir,
                                          std::vector<SkippedRow>* skipped) {
  std::vector<Row> rows;
  for (const NumberedLine& line : ReadLines(csv)) {
    const std::string text = Trim(line.text);
    if (text.empty() || text[0] == '#') continue;
    const size_t comma = text.find(',');
    const std::optional<int64_t> ns =
        comma == std::string::npos ? std::nullopt : ParseInt64(text.substr(0, comma));
    const std::string name = comma == std::string::npos ? "" : Trim(text.substr(comma + 1));
    if (!ns || name.empty()) {
      throw InputError(Where(csv, line.number) + ": expected '<timestamp_ns>,<filename>', got '" +
                       text.substr(0, 100) + (text.size() > 100 ? "...'" : "'"));
    }
    rows.push_back({line.number, *ns, image_dir / name});
  }
  std::vector<SequenceFrame> frames = OrderedFrames(csv, std::move(rows), skipped);
  RequireFrames(csv, frames);
  return frames;
}

// TUM rgb.txt: '#' comments, then "<seconds> <path relative to the folder>".
std::vector<SequenceFrame> ReadTumIndex(const fs::path& rgb_txt, const fs::path& root,
                                        std::vector<SkippedRow>* skipped) {
  std::vector<Row> rows;
  for (const NumberedLine& line : ReadLines(rgb_txt)) {
    const std::string text = Trim(line.text);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<std::string> fields = SplitWhitespace(text);
    const std::optional<int64_t> ns =
        fields.size() >= 2 ? ParseSecondsToNs(fields[0]) : std::nullopt;
    if (!ns) {
      throw InputError(Where(rgb_txt, line.number) + ": expected '<seconds> <image path>', got '" +
                       text.substr(0, 100) + (text.size() > 100 ? "...'" : "'"));
    }
    rows.push_back({line.number, *ns, root / fields[1]});
  }
  std::vector<SequenceFrame> frames = OrderedFrames(rgb_txt, std::move(rows), skipped);
  RequireFrames(rgb_txt, frames);
  return frames;
}

// KITTI times.txt: one time in seconds per line; line i goes with image_0/%06d.png.
std::vector<SequenceFrame> ReadKittiIndex(const fs::path& times_txt, const fs::path& image_dir,
                                          std::vector<SkippedRow>* skipped) {
  std::vector<Row> rows;
  for (const NumberedLine& line : ReadLines(times_txt)) {
    const std::string text = Trim(line.text);
    if (text.empty()) continue;
    const std::optional<int64_t> ns = ParseSecondsToNs(text);
    if (!ns) {
      throw InputError(Where(times_txt, line.number) + ": expected a time in seconds, got '" +
                       text.substr(0, 100) + (text.size() > 100 ? "...'" : "'"));
    }
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu.png", rows.size());  // row i: image i
    rows.push_back({line.number, *ns, image_dir / name});
  }
  std::vector<SequenceFrame> frames = OrderedFrames(times_txt, std::move(rows), skipped);
  RequireFrames(times_txt, frames);
  return frames;
}

double FpsFromTimestamps(const std::vector<SequenceFrame>& frames) {
  if (frames.size() < 2) return 30.0;
  const double span_s = (frames.back().timestamp_ns - frames.front().timestamp_ns) * 1e-9;
  return (frames.size() - 1) / span_s;
}

// The root calib.yaml (ORB-SLAM3 settings), when present, wins over the layout's own files.
std::optional<Settings> RootSettings(const fs::path& root) {
  const fs::path calib = root / "calib.yaml";
  if (!IsFile(calib)) return std::nullopt;
  return LoadSettings(calib);
}

void OpenEuroc(Sequence* seq) {
  const fs::path cam0 = seq->root / "mav0" / "cam0";
  seq->layout = "euroc";
  seq->frames = ReadEurocIndex(cam0 / "data.csv", cam0 / "data", &seq->skipped);
  const std::optional<Settings> settings = RootSettings(seq->root);
  const fs::path sensor_yaml = cam0 / "sensor.yaml";
  std::optional<SensorYaml> sensor;
  if (IsFile(sensor_yaml)) sensor = ReadEurocSensorYaml(sensor_yaml);
  if (!(settings && settings->camera) && !sensor) {
    throw InputError("'" + seq->root.string() + "': missing calibration: expected " +
                     sensor_yaml.string() + " or " + (seq->root / "calib.yaml").string());
  }
  seq->fps = FpsFromTimestamps(seq->frames);
  if (sensor) {
    seq->camera = sensor->camera;
    if (sensor->rate_hz && *sensor->rate_hz > 0) seq->fps = *sensor->rate_hz;
  }
  if (settings) settings->ApplyTo(seq);
}

void OpenTum(Sequence* seq) {
  seq->layout = "tum";
  seq->frames = ReadTumIndex(seq->root / "rgb.txt", seq->root, &seq->skipped);
  seq->fps = FpsFromTimestamps(seq->frames);
  const std::optional<Settings> settings = RootSettings(seq->root);
  const fs::path camera_txt = seq->root / "camera.txt";
  if (settings && settings->camera) {
    settings->ApplyTo(seq);
  } else if (IsFile(camera_txt)) {
    seq->camera = ReadCameraTxt(camera_txt);
    if (settings) settings->ApplyTo(seq);
  } else {
    throw InputError("'" + seq->root.string() + "': missing calibration: expected " +
                     (seq->root / "calib.yaml").string() + " (ORB-SLAM3 settings) or " +
                     camera_txt.string());
  }
}

void OpenKitti(Sequence* seq) {
  seq->layout = "kitti";
  seq->frames = ReadKittiIndex(seq->root / "times.txt", seq->root / "image_0", &seq->skipped);
  seq->fps = FpsFromTimestamps(seq->frames);
  const std::optional<Settings> settings = RootSettings(seq->root);
  const fs::path calib_txt = seq->root / "calib.txt";
  if (!(settings && settings->camera)) {
    if (!IsFile(calib_txt)) {
      throw InputError("'" + seq->root.string() + "': missing calibration: expected " +
                       calib_txt.string() + " (with a P0 line)");
    }
    seq->camera = ReadKittiCalib(calib_txt);
  }
  if (settings) settings->ApplyTo(seq);
}

// KITTI never states the image size, and settings may omit it: take it from the first image.
void FillImageSize(Sequence* seq) {
  if (seq->camera.width > 0 && seq->camera.height > 0) return;
  for (const SequenceFrame& frame : seq->frames) {
    const std::optional<cv::Mat> image = LoadImage(frame);
    if (!image) continue;
    seq->camera.width = image->cols;
    seq->camera.height = image->rows;
    return;
  }
  throw InputError("'" + seq->root.string() +
                   "': the calibration gives no image size and no image could be read");
}

}  // namespace

Sequence OpenSequence(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError("'" + dir.string() + "': no such folder");
  if (!IsDir(dir)) throw InputError("'" + dir.string() + "': not a folder");
  if (fs::directory_iterator(dir, ec) == fs::directory_iterator()) {
    throw InputError("'" + dir.string() + "': empty folder" +
                     (ec ? " (" + ec.message() + ")" : ""));
  }
  Sequence seq;
  seq.root = dir;
  if (IsFile(dir / "mav0" / "cam0" / "data.csv")) {
    OpenEuroc(&seq);
  } else if (IsFile(dir / "rgb.txt")) {
    OpenTum(&seq);
  } else if (IsFile(dir / "times.txt") && IsDir(dir / "image_0")) {
    OpenKitti(&seq);
  } else {
    throw InputError("'" + dir.string() +
                     "': not a sequence folder: expected mav0/cam0/data.csv (EuRoC, this "
                     "project), rgb.txt (TUM) or times.txt with image_0/ (KITTI odometry)");
  }
  FillImageSize(&seq);
  if (IsFile(dir / "groundtruth.txt")) seq.groundtruth_tum = dir / "groundtruth.txt";
  spdlog::debug("{}: {} layout, {} frames, {}x{}, fx {} fps {:.3f}", dir.string(), seq.layout,
                seq.frames.size(), seq.camera.width, seq.camera.height, seq.camera.fx, seq.fps);
  return seq;
}

std::optional<cv::Mat> LoadImage(const SequenceFrame& frame) {
  if (!IsFile(frame.image_path)) {
    spdlog::warn("{}: image missing; frame {} skipped", frame.image_path.string(),
                 FormatSeconds(frame.timestamp_ns));
    return std::nullopt;
  }
  cv::Mat image;
  try {
    image = cv::imread(frame.image_path.string(), cv::IMREAD_UNCHANGED);
  } catch (const std::exception& e) {
    spdlog::warn("{}: image unreadable ({}); frame skipped", frame.image_path.string(), e.what());
    return std::nullopt;
  }
  if (image.empty()) {
    spdlog::warn("{}: image unreadable or corrupt; frame {} skipped", frame.image_path.string(),
                 FormatSeconds(frame.timestamp_ns));
    return std::nullopt;
  }
  return image;
}

}  // namespace abslam
