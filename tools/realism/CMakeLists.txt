# abslam_realism: image statistics of a rendered and a real sequence, compared (realism.h).
# Added from tools/abslam/realism.cmake.
add_library(abslam_realism STATIC realism.cc realism_report.cc)
target_include_directories(abslam_realism PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(abslam_realism PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(abslam_realism PUBLIC abslam_plot slam_util opencv_core opencv_imgproc
  opencv_imgcodecs opencv_features2d opencv_video nlohmann_json::nlohmann_json)
