# slam_map: data only (Frame, KeyFrame, MapPoint, covisibility, Map/Atlas).
abslam_module(NAME slam_map
  SOURCES descriptor.cc frame.cc keyframe.cc map_point.cc map.cc
  DEPS slam_geometry slam_util ${OpenCV_LIBS})
