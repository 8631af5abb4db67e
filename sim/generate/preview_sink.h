// A FrameSink decorator that keeps a thumbnail of evenly spaced frames and, once the inner sink
// has finished, writes them as a contact sheet PNG (sim/render/contact_sheet.h). The sheet goes
// beside the sequence, not inside: the manifest covers the folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"
#include "sim/writer/frame_sink.h"

namespace abslam::sim {

class PreviewSink : public FrameSink {
 public:
  // scenario: the title, the frame count (for the spacing) and the image width.
  PreviewSink(FrameSink& inner, const Scenario& scenario, std::filesystem::path sheet_png);

  void AddImage(int64_t timestamp_ns, const cv::Mat& image) override;
  void AddDepth(int64_t timestamp_ns, const cv::Mat& depth_m) override;
  void Finish(const SequenceMeta& meta) override;
  void Abort() noexcept override;

 private:
  FrameSink& inner_;
  std::filesystem::path sheet_png_;
  std::string title_;
  int thumb_width_ = 320;
  int64_t stride_ = 1;  // every stride-th frame is kept; the sheet picks evenly among them
  int64_t count_ = 0;   // images seen
  std::vector<cv::Mat> thumbs_;
  std::vector<int64_t> stamps_;
};

}  // namespace abslam::sim
