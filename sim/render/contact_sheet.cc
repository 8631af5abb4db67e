#include "sim/render/contact_sheet.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

std::vector<size_t> EvenPicks(size_t n, int max_frames) {
  std::vector<size_t> picks;
  if (n == 0) return picks;
  const size_t k = std::min<size_t>(n, static_cast<size_t>(max_frames));
  for (size_t i = 0; i < k; ++i) {
    picks.push_back(k == 1 ? 0 : static_cast<size_t>(std::llround(double(i) * (n - 1) / (k - 1))));
  }
  return picks;
}

std::string Seconds(int64_t t_ns) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "t = %.3f s", static_cast<double>(t_ns) * 1e-9);
  return buf;
}

void WritePng(const cv::Mat& sheet, const std::filesystem::path& out_png) {
  std::vector<uint8_t> bytes;
  Require(cv::imencode(".png", sheet, bytes),
          "cannot encode contact sheet '" + out_png.string() + "'");
  WriteFileAtomic(out_png, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

void ContactSheetOptions::Check() const {
  Require(max_frames >= 1, "contact sheet: max_frames must be >= 1");
  Require(columns >= 1, "contact sheet: columns must be >= 1");
  Require(thumb_width >= 16, "contact sheet: thumb_width must be >= 16");
}

cv::Mat MakeContactSheet(const std::vector<cv::Mat>& images, const std::vector<std::string>& labels,
                         const ContactSheetOptions& options) {
  options.Check();
  Require(!images.empty(), "contact sheet: no frames");
  const std::vector<size_t> picks = EvenPicks(images.size(), options.max_frames);
  const cv::Mat& first = images[picks[0]];
  const int tw = options.thumb_width;
  const int th = std::max(1, tw * first.rows / std::max(1, first.cols));
  const int label_h = 22, pad = 6, title_h = options.title.empty() ? 0 : 30;
  const int cols = std::min<int>(options.columns, static_cast<int>(picks.size()));
  const int rows = (static_cast<int>(picks.size()) + cols - 1) / cols;
  cv::Mat sheet(title_h + rows * (th + label_h + pad) + pad, cols * (tw + pad) + pad, CV_8UC3,
                cv::Scalar(30, 30, 30));
  if (!options.title.empty()) {
    cv::putText(sheet, options.title, cv::Point(pad, 21), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  }
  for (size_t i = 0; i < picks.size(); ++i) {
    cv::Mat img = images[picks[i]];
    Require(!img.empty(), "contact sheet: empty frame " + std::to_string(picks[i]));
    if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
    if (img.depth() != CV_8U) img.convertTo(img, CV_8U);
    cv::Mat thumb;
    cv::resize(img, thumb, cv::Size(tw, th), 0, 0, cv::INTER_AREA);
    const int c = static_cast<int>(i) % cols, r = static_cast<int>(i) / cols;
    const int x0 = pad + c * (tw + pad), y0 = title_h + pad + r * (th + label_h + pad);
    thumb.copyTo(sheet(cv::Rect(x0, y0, tw, th)));
    const std::string label = picks[i] < labels.size() ? labels[picks[i]] : "";
    cv::putText(sheet, label, cv::Point(x0 + 2, y0 + th + 16), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  }
  return sheet;
}

void WriteContactSheet(const std::vector<cv::Mat>& images,
                       const std::vector<int64_t>& timestamps_ns,
                       const std::filesystem::path& out_png, const ContactSheetOptions& options) {
  std::vector<std::string> labels;
  labels.reserve(timestamps_ns.size());
  for (int64_t t : timestamps_ns) labels.push_back(Seconds(t));
  WritePng(MakeContactSheet(images, labels, options), out_png);
}

void WriteContactSheet(const std::vector<std::filesystem::path>& image_paths,
                       const std::vector<int64_t>& timestamps_ns,
                       const std::filesystem::path& out_png, const ContactSheetOptions& options) {
  options.Check();
  Require(!image_paths.empty(), "contact sheet: no frames");
  Require(timestamps_ns.size() == image_paths.size(),
          "contact sheet: " + std::to_string(image_paths.size()) + " frames but " +
              std::to_string(timestamps_ns.size()) + " timestamps");
  // Read only the frames that will be shown.
  const std::vector<size_t> picks = EvenPicks(image_paths.size(), options.max_frames);
  std::vector<cv::Mat> images;
  std::vector<std::string> labels;
  for (size_t i : picks) {
    cv::Mat img = cv::imread(image_paths[i].string(), cv::IMREAD_UNCHANGED);
    Require(!img.empty(), "contact sheet: cannot read frame '" + image_paths[i].string() + "'");
    images.push_back(img);
    labels.push_back(Seconds(timestamps_ns[i]));
  }
  ContactSheetOptions o = options;
  o.max_frames = static_cast<int>(images.size());
  WritePng(MakeContactSheet(images, labels, o), out_png);
}

}  // namespace abslam::sim
