// Deterministic procedural textures (asphalt with markings, kerbs, grass, facades, ...), drawn
// with OpenCV into 8-bit sRGB BGR images and converted to Texture (RGBA, row 0 = top).
// Used by the renderer for the road and by tools/make_scenes for the scene assets.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "sim/render/render_types.h"

namespace abslam::sim {

// BGR 8-bit -> Texture (RGBA, sRGB). An optional single-channel mask gives alpha.
Texture TextureFromBgr(const cv::Mat& bgr, const std::string& name, const cv::Mat& alpha = {});

// Adds fine grain: per-pixel Gaussian noise of `sigma` grey levels plus speckles.
void AddGrain(cv::Mat& bgr, double sigma, double speckle_density, cv::RNG& rng);

// Carriageway texture: uv.x 0..1 across the road (left to right), v covers `length_m` metres.
// Lane lines at k/lanes (dashed), solid edge lines, asphalt grain, cracks and patches. grain
// scales the fine grain's contrast and the speckles' density (1 = the default texture).
cv::Mat MakeRoadSurface(int lanes, double width_m, double length_m, uint64_t seed,
                        double grain = 1.0);
// Kerb and shoulder: paving slabs with joints, 4 m x 4 m per tile.
cv::Mat MakeShoulder(uint64_t seed);
// Grass and dirt, 8 m x 8 m per tile.
cv::Mat MakeGround(uint64_t seed);

inline constexpr double kRoadTextureLengthM = 16.0;
inline constexpr double kShoulderTileM = 4.0;
inline constexpr double kGroundTileM = 8.0;

}  // namespace abslam::sim
