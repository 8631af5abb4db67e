// The sequence folder of docs/formats.md, written atomically: everything goes into a hidden
// temporary sibling folder that is renamed onto the output only when complete. Images are PNG
// encoded (and hashed) on a background thread fed through a bounded queue. Timestamps are int64
// ns from the start of recording; image files are named by the 19-digit zero-padded timestamp.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>
#include <vector>

#include "sim/writer/frame_sink.h"
#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

struct WriterOptions {
  bool force = false;          // replace an existing output folder
  size_t queue_capacity = 12;  // images waiting for the encoder
  // true: the own encoder (png_encoder.h: Paeth filter, Huffman-only deflate; much faster
  // than libpng at about the same size); false: OpenCV/libpng at png_compression.
  bool fast_png = true;
  int png_compression = 1;  // zlib level for fast_png = false, 1 = fastest
  int encoder_threads = 1;
  void Check() const;
};

class SequenceWriter : public FrameSink {
 public:
  // Refuses (InputError) an existing output unless options.force, or a folder that cannot be
  // created. Nothing is left behind on failure.
  SequenceWriter(const std::filesystem::path& out_dir, const WriterOptions& options);
  ~SequenceWriter() override;  // aborts (removes the temporary folder) unless Finish() succeeded
  SequenceWriter(const SequenceWriter&) = delete;
  SequenceWriter& operator=(const SequenceWriter&) = delete;

  // Queues an 8-bit image for mav0/cam0/data/<ns>.png; blocks while the queue is full.
  void AddImage(int64_t timestamp_ns, const cv::Mat& image) override;
  // Queues metric depth (CV_32F metres) as 16-bit PNG in millimetres under mav0/depth0/data/.
  void AddDepth(int64_t timestamp_ns, const cv::Mat& depth_m) override;
  // Writes every text file and manifest.json, then renames the folder into place.
  void Finish(const SequenceMeta& meta) override;
  // Stops the encoder and removes the temporary folder. Safe to call more than once.
  void Abort() noexcept override;

  const std::filesystem::path& out_dir() const { return out_dir_; }
  const std::filesystem::path& temp_dir() const { return temp_dir_; }
  double encode_seconds() const;  // CPU time the encoder threads spent so far

  static std::string ImageName(int64_t timestamp_ns);   // "0000000000033333333.png"
  static std::string TumSeconds(int64_t timestamp_ns);  // "0.033333333"

 private:
  struct Job {
    std::string rel_path;
    cv::Mat image;
  };
  void Enqueue(Job job);
  void EncoderLoop();
  void StopEncoders();
  void WriteText(const std::string& rel_path, const std::string& content);
  void RethrowEncoderError();

  std::filesystem::path out_dir_, temp_dir_;
  WriterOptions options_;
  std::vector<std::thread> encoders_;
  std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<Job> queue_;
  bool stop_ = false;
  size_t busy_ = 0;
  std::exception_ptr error_;
  std::map<std::string, std::string> hashes_;  // rel path -> sha256
  double encode_seconds_ = 0.0;
  bool finished_ = false, aborted_ = false;
};

// Text of the individual files (exposed for tests).
std::string CalibYaml(const SequenceMeta& meta);
std::string CameraSensorYaml(const SequenceMeta& meta);
std::string ImuCsv(const SequenceMeta& meta);
std::string ImuSensorYaml(const SequenceMeta& meta);
std::string BodyGroundTruthCsv(const SequenceMeta& meta);

}  // namespace abslam::sim
