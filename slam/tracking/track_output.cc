#include "slam/tracking/track_output.h"

namespace abslam {

const char* ToString(FrameOutcome outcome) {
  switch (outcome) {
    case FrameOutcome::kInit:
      return "init";
    case FrameOutcome::kOk:
      return "ok";
    case FrameOutcome::kLost:
      return "lost";
    case FrameOutcome::kRelocalized:
      return "relocalized";
  }
  return "lost";
}

std::optional<FrameOutcome> ParseFrameOutcome(const std::string& name) {
  for (FrameOutcome o :
       {FrameOutcome::kInit, FrameOutcome::kOk, FrameOutcome::kLost, FrameOutcome::kRelocalized}) {
    if (name == ToString(o)) return o;
  }
  return std::nullopt;
}

}  // namespace abslam
