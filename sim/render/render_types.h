// Plain data exchanged between scene building (sim/render/scene_*) and the OpenGL renderer
// (sim/render/gl_renderer); meshes themselves are sim/geometry/mesh.h. World frame: z up,
// metres.
// Colours: texture texels are sRGB-encoded bytes; every float colour here is linear RGB.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/geometry/mesh.h"

namespace abslam::sim {

struct Texture {
  std::string name;  // file it came from, for error messages
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width*height*4, sRGB, row 0 = top (v = 0 at the top)
};

struct Material {
  int texture = -1;                           // index into SceneGeometry::textures, -1 = none
  Eigen::Vector3f base_color{1.f, 1.f, 1.f};  // linear, multiplies the texture
  Eigen::Vector3f emissive{0.f, 0.f, 0.f};  // linear radiance added unlit (lamps, windows at night)
  float specular = 0.0f;                    // 0 = matte; wet roads use ~0.5
  Eigen::Vector2f uv_scale{1.f, 1.f};       // texture coordinate = mesh uv * uv_scale
  float snow_cover = 1.0f;                  // how much snow settles on up-facing parts (0 = none)
  float wet_response = 1.0f;  // how much rain darkens it and makes it shine (0 = none)
  bool double_sided = true;   // lit from both sides (thin walls, signs, leaves)
  bool alpha_test = false;    // texels with alpha < 0.5 are holes (leaves, fences)
  int draw_order = 0;  // lower first; large, often hidden surfaces (ground) last for early depth
};

struct SceneGeometry {
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  // A LOD group is drawn at level l when the nearest point of its bounding box is at least
  // lod_distance_m[l - 1] from the camera (and less than lod_distance_m[l]); level 0 nearer.
  std::vector<float> lod_distance_m;
};

struct SpotLight {
  Eigen::Vector3f position_in_cam{0, 0, 0};   // attached to the camera/vehicle (headlights)
  Eigen::Vector3f direction_in_cam{0, 0, 1};  // camera optical frame (z forward)
  Eigen::Vector3f color{0, 0, 0};             // linear intensity
  float cos_cutoff = 0.9f;
  float range_m = 40.f;
};

struct PointLight {
  Eigen::Vector3f position{0, 0, 0};  // world (street lamps)
  Eigen::Vector3f color{0, 0, 0};
  float range_m = 20.f;
};

// The light of the sky and the air (what a time of day and a weather set as one), and the
// exposure gain that brightness calls for.
struct Sky {
  Eigen::Vector3f ambient{0.35f, 0.38f, 0.45f};
  Eigen::Vector3f zenith{0.25f, 0.45f, 0.85f};
  Eigen::Vector3f horizon{0.75f, 0.82f, 0.92f};
  Eigen::Vector3f fog_color{0.8f, 0.82f, 0.85f};
  float fog_density = 0.0f;    // per metre, exponential; snow and rain raise it
  float exposure_gain = 1.0f;  // multiplies linear radiance before encoding
};

struct Lighting {
  Eigen::Vector3f sun_direction{0.3f, 0.2f, 0.93f};  // towards the sun, world frame, unit
  Eigen::Vector3f sun_color{2.5f, 2.4f, 2.2f};
  Sky sky;
  std::vector<SpotLight> spot_lights;
  std::vector<PointLight> point_lights;  // the renderer uses the nearest few
};

}  // namespace abslam::sim
