// GLSL 3.30 core sources of the renderer. Conventions: the projection maps the OpenCV pixel
// (u, v) to window (u + 0.5, v + 0.5), so GL row j is image row j (no flip on read-back).
// All colours are linear RGB radiance; encoding to sRGB happens only in the resolve pass.
#pragma once

namespace abslam::sim::shaders {

inline constexpr const char* kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_clip_from_world;
out vec3 v_pos;
out vec3 v_normal;
out vec2 v_uv;
void main() {
  v_pos = a_pos;
  v_normal = a_normal;
  v_uv = a_uv;
  gl_Position = u_clip_from_world * vec4(a_pos, 1.0);
}
)";

// Prepended with "#define ALPHA_TEST" for cut-out materials (leaves, fences).
inline constexpr const char* kSceneFragment = R"(
in vec3 v_pos;
in vec3 v_normal;
in vec2 v_uv;
uniform sampler2D u_tex;
uniform bool u_has_tex;
uniform vec3 u_base_color;
uniform vec3 u_emissive;
uniform float u_specular;
uniform vec2 u_uv_scale;
uniform float u_mat_snow;
uniform float u_mat_wet;
uniform bool u_double_sided;
uniform vec3 u_cam_pos;
uniform vec3 u_sun_dir;
uniform vec3 u_sun_color;
uniform vec3 u_ambient;
uniform vec3 u_fog_color;
uniform float u_fog_density;
uniform float u_wetness;
uniform float u_snow;
uniform int u_num_spots;
uniform vec3 u_spot_pos[2];
uniform vec3 u_spot_dir[2];
uniform vec3 u_spot_color[2];
uniform float u_spot_cos[2];
uniform float u_spot_range[2];
uniform int u_num_points;
uniform vec3 u_point_pos[8];
uniform vec3 u_point_color[8];
uniform float u_point_range[8];
out vec4 o_color;

float Luma(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

void main() {
  vec3 albedo = u_base_color;
  if (u_has_tex) {
    vec4 t = texture(u_tex, v_uv * u_uv_scale);
#ifdef ALPHA_TEST
    if (t.a < 0.5) discard;
#endif
    albedo *= t.rgb;
  }
  vec3 n = normalize(v_normal);
  vec3 to_cam = u_cam_pos - v_pos;
  float dist = length(to_cam);
  vec3 view = to_cam / max(dist, 1e-4);
  if (u_double_sided && dot(n, view) < 0.0) n = -n;
  float snow = u_snow * u_mat_snow * smoothstep(0.45, 0.8, n.z);
  albedo = mix(albedo, vec3(0.80) * (0.75 + 0.6 * Luma(albedo)), snow);
  float wet = u_wetness * u_mat_wet * (1.0 - snow);
  albedo *= mix(1.0, 0.55, wet);
  float ks = u_specular + 0.7 * wet;
  float shininess = mix(20.0, 80.0, wet);

  vec3 light = u_ambient * (0.65 + 0.35 * n.z);
  vec3 spec = vec3(0.0);
  float ndl = max(dot(n, u_sun_dir), 0.0);
  light += u_sun_color * ndl;
  if (ks > 0.0 && ndl > 0.0) {
    vec3 h = normalize(u_sun_dir + view);
    spec += u_sun_color * pow(max(dot(n, h), 0.0), shininess);
  }
  for (int i = 0; i < u_num_spots; ++i) {
    vec3 d = u_spot_pos[i] - v_pos;
    float r = length(d);
    vec3 l = d / r;
    float c = dot(-l, u_spot_dir[i]);
    float cone = smoothstep(u_spot_cos[i], mix(u_spot_cos[i], 1.0, 0.5), c);
    float att = cone / (1.0 + r * r) * (1.0 - smoothstep(0.7 * u_spot_range[i], u_spot_range[i], r));
    float nl = max(dot(n, l), 0.0);
    light += u_spot_color[i] * att * nl;
    if (ks > 0.0) spec += u_spot_color[i] * att * pow(max(dot(n, normalize(l + view)), 0.0), shininess);
  }
  for (int i = 0; i < u_num_points; ++i) {
    vec3 d = u_point_pos[i] - v_pos;
    float r = length(d);
    vec3 l = d / r;
    float att = 1.0 / (1.0 + r * r) * (1.0 - smoothstep(0.6 * u_point_range[i], u_point_range[i], r));
    float nl = max(dot(n, l), 0.0);
    light += u_point_color[i] * att * nl;
    if (ks > 0.0) spec += u_point_color[i] * att * pow(max(dot(n, normalize(l + view)), 0.0), shininess);
  }
  vec3 col = albedo * light + ks * spec + u_emissive;
  float fog = 1.0 - exp(-u_fog_density * dist);
  o_color = vec4(mix(col, u_fog_color, fog), 1.0);
}
)";

// Full-screen triangle at the far plane; used by the sky, the accumulation and the resolve.
inline constexpr const char* kFullscreenVertex = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

inline constexpr const char* kSkyFragment = R"(#version 330 core
uniform mat3 u_world_from_cam;
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform vec3 u_sun_dir;
uniform vec3 u_sun_color;
uniform vec3 u_zenith;
uniform vec3 u_horizon;
uniform vec3 u_fog_color;
uniform float u_fog_density;
out vec4 o_color;
void main() {
  vec2 uv = gl_FragCoord.xy - 0.5;
  vec3 ray_cam = vec3((uv.x - u_intrinsics.z) / u_intrinsics.x, (uv.y - u_intrinsics.w) / u_intrinsics.y, 1.0);
  vec3 ray = normalize(u_world_from_cam * ray_cam);
  float el = max(ray.z, 0.0);
  vec3 sky = mix(u_horizon, u_zenith, pow(el, 0.55));
  float s = dot(ray, u_sun_dir);
  sky += u_sun_color * (0.25 * pow(max(s, 0.0), 24.0) + 6.0 * smoothstep(0.9994, 0.9997, s));
  sky = mix(sky, u_fog_color, clamp(u_fog_density * 35.0, 0.0, 0.9));
  o_color = vec4(sky, 1.0);
}
)";

// Adds one sub-frame, weighted, into the accumulation target (additive blending).
inline constexpr const char* kAccumulateFragment = R"(#version 330 core
uniform sampler2D u_src;
uniform float u_weight;
out vec4 o_color;
void main() { o_color = vec4(u_weight * texelFetch(u_src, ivec2(gl_FragCoord.xy), 0).rgb, 1.0); }
)";

// Falling rain (lines) or snow (points) in a box that travels with the camera.
inline constexpr const char* kParticleVertex = R"(#version 330 core
layout(location = 0) in vec4 a_seed;  // xyz in [0,1), w = 0 head / 1 tail of a rain streak
uniform mat4 u_clip_from_world;
uniform vec3 u_cam_pos;
uniform vec3 u_box;
uniform vec3 u_velocity;
uniform float u_time;
uniform float u_streak_s;
uniform float u_point_px;
uniform float u_fx;
uniform vec3 u_base;        // radiance of a particle from ambient light
uniform int u_num_spots;
uniform vec3 u_spot_pos[2];
uniform vec3 u_spot_dir[2];
uniform vec3 u_spot_color[2];
uniform float u_spot_cos[2];
out vec3 v_color;
void main() {
  vec3 q = a_seed.xyz * u_box + u_velocity * u_time;
  vec3 rel = mod(q - u_cam_pos, u_box) - 0.5 * u_box;
  vec3 p = u_cam_pos + rel - a_seed.w * u_velocity * u_streak_s;
  vec3 c = u_base;
  for (int i = 0; i < u_num_spots; ++i) {
    vec3 d = u_spot_pos[i] - p;
    float r = length(d);
    float cone = smoothstep(u_spot_cos[i], mix(u_spot_cos[i], 1.0, 0.5), dot(-d / r, u_spot_dir[i]));
    c += 0.5 * u_spot_color[i] * cone / (1.0 + r * r);
  }
  v_color = c;
  gl_Position = u_clip_from_world * vec4(p, 1.0);
  gl_PointSize = clamp(u_point_px * u_fx / max(gl_Position.w, 0.1), 1.0, 6.0);
}
)";

inline constexpr const char* kParticleFragment = R"(#version 330 core
in vec3 v_color;
uniform float u_alpha;
out vec4 o_color;
void main() { o_color = vec4(v_color, u_alpha); }
)";

// Linear radiance -> gain, contrast, vignetting, shot + read noise, sRGB, 8 bits.
inline constexpr const char* kResolveFragment = R"(#version 330 core
uniform sampler2D u_src;
uniform float u_gain;
uniform float u_contrast;
uniform float u_contrast_mean;
uniform float u_vignetting;
uniform vec2 u_center;
uniform float u_corner_r2;
uniform float u_full_well;
uniform float u_read_sigma;  // grey levels
uniform uint u_seed;
uniform bool u_grey;
out vec4 o_color;

uint Hash(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return x;
}
float Uniform01(inout uint state) {
  state = Hash(state);
  return (float(state >> 8) + 0.5) * (1.0 / 16777216.0);
}
vec2 Gauss2(inout uint state) {
  float u1 = Uniform01(state);
  float u2 = Uniform01(state);
  float r = sqrt(-2.0 * log(u1));
  return r * vec2(cos(6.2831853 * u2), sin(6.2831853 * u2));
}
float Srgb(float x) {
  x = clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}
float Sensor(float x, inout uint state) {
  x = max(x, 0.0);
  vec2 g = Gauss2(state);
  x += g.x * sqrt(x * u_gain / u_full_well);
  float e = Srgb(x) * 255.0 + g.y * u_read_sigma;
  return clamp(floor(e + 0.5), 0.0, 255.0) / 255.0;
}
void main() {
  ivec2 pix = ivec2(gl_FragCoord.xy);
  vec3 c = texelFetch(u_src, pix, 0).rgb * u_gain;
  c = mix(vec3(u_contrast_mean), c, u_contrast);
  vec2 d = gl_FragCoord.xy - 0.5 - u_center;
  c *= 1.0 - u_vignetting * dot(d, d) / u_corner_r2;
  uint state = Hash(uint(pix.x) + 7919u * uint(pix.y) + u_seed * 0x9E3779B9u);
  if (u_grey) {
    float y = dot(c, vec3(0.2126, 0.7152, 0.0722));
    o_color = vec4(Sensor(y, state), 0.0, 0.0, 1.0);
  } else {
    o_color = vec4(Sensor(c.r, state), Sensor(c.g, state), Sensor(c.b, state), 1.0);
  }
}
)";

// Metric depth along the optical axis, for RenderDepth.
inline constexpr const char* kDepthFragment = R"(#version 330 core
in vec3 v_pos;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 u_cam_pos;
uniform vec3 u_cam_z;
out vec4 o_color;
void main() { o_color = vec4(dot(v_pos - u_cam_pos, u_cam_z), 0.0, 0.0, 1.0); }
)";

}  // namespace abslam::sim::shaders
