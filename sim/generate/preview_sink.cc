#include "sim/generate/preview_sink.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "sim/generate/generate.h"
#include "sim/render/contact_sheet.h"

namespace abslam::sim {

PreviewSink::PreviewSink(FrameSink& inner, const Scenario& scenario,
                         std::filesystem::path sheet_png)
    : inner_(inner),
      sheet_png_(std::move(sheet_png)),
      title_(scenario.name + " (" + scenario.time_of_day + ", " + scenario.weather + ")"),
      thumb_width_(std::min(320, scenario.camera.width / 2)),
      stride_(std::max<int64_t>(1, MaxFrames(scenario) / 48)) {}

void PreviewSink::AddImage(int64_t timestamp_ns, const cv::Mat& image) {
  if (count_++ % stride_ == 0) {
    cv::Mat thumb;
    cv::resize(image, thumb, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    thumbs_.push_back(thumb);
    stamps_.push_back(timestamp_ns);
  }
  inner_.AddImage(timestamp_ns, image);
}

void PreviewSink::AddDepth(int64_t timestamp_ns, const cv::Mat& depth_m) {
  inner_.AddDepth(timestamp_ns, depth_m);
}

void PreviewSink::Finish(const SequenceMeta& meta) {
  inner_.Finish(meta);
  ContactSheetOptions sheet;
  sheet.title = title_;
  sheet.thumb_width = thumb_width_;
  WriteContactSheet(thumbs_, stamps_, sheet_png_, sheet);
}

void PreviewSink::Abort() noexcept { inner_.Abort(); }

}  // namespace abslam::sim
