// Procedural PNG textures of the scene assets (facades, glass, signs, cars, trees, campus
// materials). Deterministic: each takes a seed. 8-bit BGR (or BGRA for cut-outs), sRGB.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>

namespace abslam::make_scenes {

struct FacadeLayout {
  int floors = 3;
  int columns = 4;            // window columns
  bool shop = true;           // ground floor shop window, door and sign band
  bool light_render = false;  // a pale rendered wall instead of the town's painted colours
};

cv::Mat Facade(const FacadeLayout& layout, uint32_t seed);  // whole front, 512 x 512
cv::Mat SideWall(uint32_t seed);                            // tiles every 4 m
cv::Mat Roof(uint32_t seed);                                // tiles every 4 m
cv::Mat Glass(uint32_t seed);                               // window panes, 256 x 256
cv::Mat Signs(uint32_t seed);                               // 4 shop signs stacked, 512 x 512
cv::Mat CarBody(uint32_t seed);                             // side/top atlas, light grey
cv::Mat Tyre(uint32_t seed);
cv::Mat Bark(uint32_t seed);
cv::Mat Leaves(uint32_t seed);
cv::Mat Metal(uint32_t seed);
cv::Mat TrafficSigns(uint32_t seed);  // 4 plates side by side, 512 x 128
cv::Mat Brick(uint32_t seed);         // tiles every 2 m
cv::Mat Hedge(uint32_t seed);         // tiles every 2 m
cv::Mat Wood(uint32_t seed);          // tiles every 1 m
cv::Mat Lawn(uint32_t seed);          // tiles every 4 m, mowing stripes
cv::Mat OfficeFacade(uint32_t seed);  // campus building front, 512 x 512

// Writes img as a PNG (maximum compression: the same image gives the same bytes), atomically.
void WritePng(const std::filesystem::path& path, const cv::Mat& img);

}  // namespace abslam::make_scenes
