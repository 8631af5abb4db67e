# slam_match: descriptor matching, projection search, rotation histogram, optical flow.
# Two source groups: the optical-flow path (KLT matcher, budget, grid, rotation histogram) and
# ORB-SLAM3's descriptor matcher.
set(SLAM_MATCH_FLOW_SOURCES flow_matcher.cc klt_backend.cc klt.cc klt_avx2.cc klt_base.cc flow_budget.cc keypoint_grid.cc rotation_histogram.cc)
set(SLAM_MATCH_CORE_SOURCES orb_matcher.cc)
abslam_module(NAME slam_match
  SOURCES ${SLAM_MATCH_FLOW_SOURCES} ${SLAM_MATCH_CORE_SOURCES}
  DEPS slam_util slam_geometry slam_map ${OpenCV_LIBS})
# The KLT kernel twice: with AVX2 and for any x86-64 (KltTrack picks by the CPU).
set_source_files_properties(klt_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
