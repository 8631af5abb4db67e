// The per-frame tracking stage of ORB-SLAM3 monocular with the ORB-SLAM3AB optical-flow parts
// (docs/tracking.md). The Tracker runs ORB-SLAM3's state machine (NOT_INITIALIZED, OK,
// RECENTLY_LOST, LOST) and hands each step to a part with its own state and options:
// Initializer (two-view start), FlowPath (the flow gate and the KLT path), LostFrameRecovery
// (the anchor's prediction), Relocalizer, LocalMapSearch, FlowSeeds, over the MotionModel.
// Poses are cam_from_world in the active map's frame; timestamps in ns; pixels undistorted.
// Lock policy: map.h. Tracking never includes mapping; new keyframes are handed out in
// TrackOutput and the system passes them to the mapping stage.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "slam/feature/extraction_ahead.h"
#include "slam/feature/orb_extractor.h"
#include "slam/map/map.h"
#include "slam/tracking/flow_path.h"
#include "slam/tracking/flow_seeds.h"
#include "slam/tracking/initializer.h"
#include "slam/tracking/local_map_search.h"
#include "slam/tracking/lost_frame_recovery.h"
#include "slam/tracking/motion_model.h"
#include "slam/tracking/relocalizer.h"
#include "slam/tracking/track_output.h"
#include "slam/tracking/tracking_options.h"

namespace abslam {

class Tracker {
 public:
  // mapping_idle: true when the mapping stage accepts a keyframe now (ORB-SLAM's
  // AcceptKeyFrames). interrupt_mapping: asks mapping to abort its bundle adjustment.
  Tracker(const TrackingOptions& options, const PinholeCamera& camera, Atlas* atlas,
          std::function<bool()> mapping_idle, std::function<void()> interrupt_mapping);
  ~Tracker();

  // One input image (grey or colour; rgb as Camera.RGB). Timestamps strictly increasing.
  TrackOutput Track(const cv::Mat& image, int64_t timestamp_ns, bool rgb = false);
  // The image that follows the one the next Track call is given (the threaded runner's
  // pipelining): that call starts its ORB extraction on a second thread as soon as its own
  // frame is extracted, and the following Track takes the result (the same bytes as an
  // extraction in place; redone in place if the tracker's state chose the other extractor).
  void SetNextImage(const cv::Mat& image, int64_t timestamp_ns, bool rgb = false);
  // A prepared frame: keypoints (measured pixels) and descriptors from any source, e.g. a
  // simulator's ground-truth correspondences. The flow path is unavailable for such frames.
  TrackOutput TrackKeypoints(std::vector<cv::KeyPoint> keypoints, cv::Mat descriptors,
                             int64_t timestamp_ns);
  // A frame that could not be read: recorded as not tracked; the flow chain is broken.
  TrackOutput SkipFrame(int64_t timestamp_ns);
  // Extra relocalisation candidates (place recognition); not owned, nullptr = none.
  void SetCandidateSource(KeyFrameCandidateSource* source) {
    relocalizer_.SetCandidateSource(source);
  }

  TrackState state() const { return state_; }
  const std::vector<FrameRecord>& records() const { return records_; }
  // Frames whose keypoints came from the extraction started ahead (SetNextImage).
  int frames_extracted_ahead() const { return frames_extracted_ahead_; }

 private:
  void StartNewMapIfLost();
  // The frame's keypoints, from the extraction started ahead when it matches, else extracted
  // here; the extraction's wall and CPU ms in *extract_ms, *extract_cpu_ms.
  Frame MakeFrame(const cv::Mat& grey, int64_t timestamp_ns, double* extract_ms,
                  double* extract_cpu_ms);
  // The initialisation extractor (more features) until a map is a second old, else the usual.
  OrbExtractor* ExtractorFor(EntityId frame_id) const;
  TrackOutput TrackPrepared(Frame* frame);
  void Initialize(Frame* frame, TrackOutput* out);
  void TrackFrame(Frame* frame, TrackOutput* out);
  // State OK: the motion model (through the flow gate in AB mode), else the reference keyframe.
  bool TrackFromLastFrame(Frame* frame, TrackOutput* out);
  // State RECENTLY_LOST: the anchor's prediction (AB mode; *recovered set), else
  // relocalisation.
  bool TrackLostFrame(Frame* frame, TrackOutput* out, bool* recovered);
  // Place recognition in the older maps of the atlas (not discarded, not young): on success the
  // tracker continues in that map, whose mutex it then holds until the frame is done.
  KeyFrame* RelocalizeInOlderMap(Frame* frame, TrackOutput* out);
  bool TrackReferenceKeyFrame(Frame* frame, TrackOutput* out);
  // AB mode with no motion: TrackReferenceKeyFrame when it keeps >= Flow.gateMin points,
  // else the flow path from a zero-motion prior.
  bool TrackReferenceKeyFrameOrFlow(Frame* frame, TrackOutput* out);
  bool TrackWithMotionModel(Frame* frame, TrackOutput* out);
  // recovered: the frame's pose came from the lost-frame recovery.
  bool TrackLocalMap(Frame* frame, TrackOutput* out, bool recovered = false);
  bool NeedNewKeyFrame(const Frame& frame) const;
  KeyFrame* CreateNewKeyFrame(Frame* frame);
  void Record(const Frame& frame, bool tracked);
  FlowPath::Context FlowContext();

  TrackingOptions options_;
  PinholeCamera camera_;
  ImageBounds bounds_;
  std::shared_ptr<const ScalePyramid> pyramid_;
  Atlas* atlas_;
  Map* map_ = nullptr;  // active map
  std::function<bool()> mapping_idle_;
  std::function<void()> interrupt_mapping_;
  std::unique_ptr<OrbExtractor> extractor_, init_extractor_;
  ExtractionAhead ahead_;  // after the extractors: it may use one until destroyed
  cv::Mat next_grey_;      // SetNextImage's image, until Track starts its extraction
  int64_t next_timestamp_ns_ = 0;
  int frames_extracted_ahead_ = 0;
  std::unique_ptr<FlowMatcher> flow_;  // AB mode only, shared by the flow parts

  // The parts (the flow parts exist in AB mode only).
  MotionModel motion_;
  LocalMapSearch local_map_;
  std::unique_ptr<Initializer> initializer_;
  Relocalizer relocalizer_;
  std::unique_ptr<FlowPath> flow_path_;
  std::unique_ptr<FlowSeeds> seeds_;
  std::unique_ptr<LostFrameRecovery> recovery_;

  TrackState state_ = TrackState::kNotInitialized;
  EntityId next_frame_id_ = 1;
  KeyFrame* reference_kf_ = nullptr;
  EntityId last_kf_frame_id_ = 0;
  EntityId last_reloc_frame_id_ = 0;
  EntityId init_frame_id_ = 0;  // frame at which the current map was initialised
  int64_t lost_timestamp_ns_ = 0;
  int last_inliers_ = 0;
  std::optional<Eigen::Vector3d> last_known_center_;  // relocalisation searches near it
  std::vector<FrameRecord> records_;
  std::unique_lock<std::mutex> older_map_lock_;  // the map moved to by RelocalizeInOlderMap
};

}  // namespace abslam
