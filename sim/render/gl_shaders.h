// GLSL 3.30 core sources of the renderer. Conventions: the projection maps the OpenCV pixel
// (u, v) to window (u + 0.5, v + 0.5), so GL row j is image row j (no flip on read-back).
// Colours are linear RGB radiance. Variants are chosen with #defines prepended at link time:
//   PIXEL_LIGHTS  headlights and street lamps per pixel (night); day lighting is per vertex
//   FUSED         write the final 8-bit sensor value directly (no blur: one pass, no resolve)
//   ALPHA_TEST    cut-out textures (leaves, fences)
//   WET           specular highlights of headlights and lamps (rain); dry nights skip them
//   SNOW          snow cover on up-facing surfaces (per-pixel albedo blend)
//   SHADOWS       the sun's light and highlights are scaled per pixel by the shadow map's
//                 visibility (u_shadow, 2x2 percentage-closer); the sky light is not shadowed
//   Without PIXEL_LIGHTS and SNOW the scene shading is albedo * v_mul + v_add with both terms
//   (light, specular, emissive, fog, wet darkening) folded per vertex: fewer varyings and
//   less per-pixel work (fragment shading dominates on llvmpipe).
#pragma once

namespace abslam::sim::shaders {

inline constexpr const char* kVersion = "#version 330 core\n";

// GREY: every colour is one float (luminance); otherwise linear RGB. Grey frames are the
// default output and cost about a third of the shading work on llvmpipe.
inline constexpr const char* kTypes = R"(
#ifdef GREY
#define C float
#define TEXC(t) ((t).r * (t).r)
#define TEXA(t) ((t).g)
#define FETCHC(t) ((t).r)
#else
#define C vec3
#define TEXC(t) ((t).rgb)
#define TEXA(t) ((t).a)
#define FETCHC(t) ((t).rgb)
#endif
float Luma(float c) { return c; }
float Luma(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }
vec4 Linear(float c) { return vec4(c, c, c, 1.0); }
vec4 Linear(vec3 c) { return vec4(c, 1.0); }
)";

// Gain, contrast, vignetting, shot + read noise, sRGB encoding and quantisation to 8 bits.
inline constexpr const char* kSensor = R"(
uniform float u_gain;
uniform float u_contrast;
uniform float u_contrast_mean;
uniform float u_vignetting;
uniform vec2 u_center;
uniform float u_corner_r2;
uniform float u_inv_full_well;
uniform float u_read_sigma;  // grey levels
uniform ivec2 u_noise_offset;
uniform sampler2D u_noise;   // 1024 x 512 x 2 standard normal values / 32 (snorm8)

// sRGB encoding; above the linear toe a three-square-root fit (within 0.6 grey levels of the
// exact 1.055 x^(1/2.4) - 0.055) is used: pow() is the single most expensive op on llvmpipe.
float Srgb(float x) {
  x = clamp(x, 0.0, 1.0);
  float s1 = sqrt(x), s2 = sqrt(s1), s3 = sqrt(s2);
  return x <= 0.0031308 ? 12.92 * x : 0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3;
}
float Encode(float x, float n_shot, float n_read) {
  x = max(x, 0.0);
  x += n_shot * sqrt(x * u_gain * u_inv_full_well);
  float e = Srgb(x) * 255.0 + n_read * u_read_sigma;
  return clamp(floor(e + 0.5), 0.0, 255.0) / 255.0;
}
vec4 SensorOut(C c) {
  c *= u_gain;
  c = mix(C(u_contrast_mean), c, u_contrast);
  vec2 d = gl_FragCoord.xy - 0.5 - u_center;
  c *= 1.0 - u_vignetting * dot(d, d) / u_corner_r2;
  vec4 n = (127.0 / 32.0) * texelFetch(u_noise, (ivec2(gl_FragCoord.xy) + u_noise_offset) & ivec2(1023, 511), 0);
#ifdef GREY
  return vec4(Encode(c, n.x, n.y), 0.0, 0.0, 1.0);
#else
  return vec4(Encode(c.r, n.x, n.y), Encode(c.g, n.y, -n.x), Encode(c.b, -n.x, n.y), 1.0);
#endif
}
#ifdef FUSED
#define OUTPUT(c) SensorOut(c)
#else
#define OUTPUT(c) Linear(c)
#endif
)";

inline constexpr const char* kSceneVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_clip_from_world;
uniform vec3 u_cam_pos;
uniform vec3 u_sun_dir;
uniform C u_sun_color;
uniform C u_ambient;
uniform float u_fog_density;
uniform float u_wetness;
uniform float u_snow;
uniform vec2 u_uv_scale;
uniform float u_specular;
uniform float u_mat_snow;
uniform float u_mat_wet;
uniform bool u_double_sided;
#if defined(PIXEL_LIGHTS) || defined(SNOW)
#define PER_PIXEL_ALBEDO 1
#endif
out vec2 v_uv;
#ifdef PER_PIXEL_ALBEDO
out C v_light;
out C v_spec;
out float v_fog;
out float v_snow;
out float v_wet;
#else
uniform C u_emissive;
uniform C u_fog_color;
out C v_mul;  // shaded = albedo * v_mul + v_add
out C v_add;
#endif
#ifdef PIXEL_LIGHTS
out vec3 v_pos;
out vec3 v_normal;
#endif
#ifdef SHADOWS
uniform mat4 u_shadow_from_world;  // world -> shadow map texture coordinates and depth, [0, 1]
out vec3 v_shadow;
out C v_sun_mul;  // the sun's part of the shading, scaled by the visibility per pixel
out C v_sun_add;
#endif
void main() {
  vec3 n = normalize(a_normal);
  vec3 to_cam = u_cam_pos - a_pos;
  float dist = length(to_cam);
  vec3 view = to_cam / max(dist, 1e-4);
  if (u_double_sided && dot(n, view) < 0.0) n = -n;
  float snow = u_snow * u_mat_snow * smoothstep(0.45, 0.8, n.z);
  float wet = u_wetness * u_mat_wet * (1.0 - snow);
  float ks = u_specular + 0.7 * wet;
  float ndl = max(dot(n, u_sun_dir), 0.0);
  C light = u_ambient * (0.65 + 0.35 * n.z) + u_sun_color * ndl;
  C spec = C(0.0);
  if (ks > 0.0 && ndl > 0.0) {
    spec = ks * u_sun_color * pow(max(dot(n, normalize(u_sun_dir + view)), 0.0), mix(20.0, 80.0, wet));
  }
  float fog = exp(-u_fog_density * dist);
#ifdef SHADOWS
  C sun = u_sun_color * ndl;
  light -= sun;
  v_shadow = (u_shadow_from_world * vec4(a_pos, 1.0)).xyz;
#ifdef PER_PIXEL_ALBEDO
  v_sun_mul = sun;
  v_sun_add = spec;
  spec = C(0.0);
#else
  v_sun_mul = sun * ((1.0 - 0.45 * wet) * fog);
  v_sun_add = spec * fog;
  spec = C(0.0);
#endif
#endif
#ifdef PER_PIXEL_ALBEDO
  v_light = light;
  v_spec = spec;
  v_fog = fog;
  v_snow = snow;
  v_wet = wet;
#else
  // mix(fog_color, albedo * (1 - 0.45 wet) * light + spec + emissive, fog), expanded.
  v_mul = light * ((1.0 - 0.45 * wet) * fog);
  v_add = (spec + u_emissive) * fog + u_fog_color * (1.0 - fog);
#endif
  v_uv = a_uv * u_uv_scale;
#ifdef PIXEL_LIGHTS
  v_pos = a_pos;
  v_normal = n;
#endif
  gl_Position = u_clip_from_world * vec4(a_pos, 1.0);
}
)";

inline constexpr const char* kSceneFragment = R"(
#if defined(PIXEL_LIGHTS) || defined(SNOW)
#define PER_PIXEL_ALBEDO 1
#endif
in vec2 v_uv;
#ifdef PER_PIXEL_ALBEDO
in C v_light;
in C v_spec;
in float v_fog;
in float v_snow;
in float v_wet;
#else
in C v_mul;
in C v_add;
#endif
#ifdef PIXEL_LIGHTS
in vec3 v_pos;
in vec3 v_normal;
uniform vec3 u_cam_pos;
uniform float u_specular;
uniform int u_num_spots;
uniform vec3 u_spot_pos[2];
uniform vec3 u_spot_dir[2];
uniform C u_spot_color[2];
uniform float u_spot_cos[2];
uniform float u_spot_range[2];
uniform int u_num_points;
uniform vec3 u_point_pos[4];
uniform C u_point_color[4];
uniform float u_point_inv_range2[4];
#endif
#ifdef SHADOWS
in vec3 v_shadow;
in C v_sun_mul;
in C v_sun_add;
uniform sampler2DShadow u_shadow;
#endif
uniform sampler2D u_tex;
uniform bool u_has_tex;
uniform C u_base_color;
uniform C u_emissive;
uniform C u_fog_color;
out vec4 o_color;

void main() {
  C albedo = u_base_color;
  if (u_has_tex) {
    vec4 t = texture(u_tex, v_uv);
#ifdef ALPHA_TEST
    if (TEXA(t) < 0.5) discard;
#endif
    albedo *= TEXC(t);
  }
#ifdef SHADOWS
  float lit = texture(u_shadow, v_shadow);
#endif
#ifndef PER_PIXEL_ALBEDO
#ifdef SHADOWS
  o_color = OUTPUT(albedo * (v_mul + lit * v_sun_mul) + (v_add + lit * v_sun_add));
#else
  o_color = OUTPUT(albedo * v_mul + v_add);
#endif
#else
#ifdef SNOW
  albedo = mix(albedo, C(0.80) * (0.75 + 0.6 * Luma(albedo)), v_snow);
#endif
  albedo *= 1.0 - 0.45 * v_wet;
  C light = v_light;
  C spec = v_spec;
#ifdef SHADOWS
  light += lit * v_sun_mul;
  spec += lit * v_sun_add;
#endif
#ifdef PIXEL_LIGHTS
  vec3 n = normalize(v_normal);
  vec3 view = normalize(u_cam_pos - v_pos);
  float ks = u_specular + 0.7 * v_wet;
  for (int i = 0; i < u_num_spots; ++i) {
    vec3 d = u_spot_pos[i] - v_pos;
    float r2 = dot(d, d);
    vec3 l = d * inversesqrt(r2);
    float cone = clamp((dot(-l, u_spot_dir[i]) - u_spot_cos[i]) / (1.0 - u_spot_cos[i]) * 2.0, 0.0, 1.0);
    float att = cone * cone / (1.0 + r2);
    light += u_spot_color[i] * (att * max(dot(n, l), 0.0));
#ifdef WET
    float h = max(dot(n, normalize(l + view)), 0.0);
    h *= h; h *= h; h *= h; h *= h; h *= h;  // ^32
    spec += u_spot_color[i] * (ks * att * h);
#endif
  }
  for (int i = 0; i < u_num_points; ++i) {
    vec3 d = u_point_pos[i] - v_pos;
    float r2 = dot(d, d);
    vec3 l = d * inversesqrt(r2);
    float fade = clamp(1.0 - r2 * u_point_inv_range2[i], 0.0, 1.0);
    float att = fade * fade / (1.0 + r2);
    light += u_point_color[i] * (att * max(dot(n, l), 0.0));
#ifdef WET
    float h = max(dot(n, normalize(l + view)), 0.0);
    h *= h; h *= h; h *= h; h *= h; h *= h;
    spec += u_point_color[i] * (ks * att * h);
#endif
  }
#endif
  C col = albedo * light + spec + u_emissive;
  o_color = OUTPUT(mix(u_fog_color, col, v_fog));
#endif
}
)";

// Full-screen triangle at the far plane; used by the sky, the accumulation and the resolve.
// v_ray is the camera-frame ray (z = 1) of the pixel, exact under linear interpolation.
// SKY_CLIP: clipped to the rays with dot(ray, u_sky_normal) >= 0 (linear in the pixel, so
// the clip is exact): the sky pass then rasterises only the part of the image where sky can
// show, instead of depth-testing every pixel.
inline constexpr const char* kFullscreenVertex = R"(
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform vec2 u_size;
uniform mat3 u_world_from_cam;
#ifdef SKY_CLIP
uniform vec3 u_sky_normal;
#endif
out vec3 v_ray;
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  vec2 uv = (p * 0.5 + 0.5) * u_size - 0.5;
  v_ray = u_world_from_cam * vec3((uv.x - u_intrinsics.z) / u_intrinsics.x,
                                  (uv.y - u_intrinsics.w) / u_intrinsics.y, 1.0);
#ifdef SKY_CLIP
  gl_ClipDistance[0] = dot(v_ray, u_sky_normal);
#endif
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

inline constexpr const char* kSkyFragment = R"(
in vec3 v_ray;
uniform vec3 u_sun_dir;
uniform C u_sun_color;
uniform C u_zenith;
uniform C u_horizon;
uniform C u_fog_color;
uniform float u_haze;
out vec4 o_color;
void main() {
  vec3 ray = normalize(v_ray);
  float el = max(ray.z, 0.0);
  C sky = mix(u_horizon, u_zenith, sqrt(el));
  float s = max(dot(ray, u_sun_dir), 0.0);
  float g = s * s; g *= g; g *= g; g *= g;  // ^16
  sky += u_sun_color * (0.25 * g + (s > 0.99965 ? 6.0 : 0.0));
  o_color = OUTPUT(mix(sky, u_fog_color, u_haze));
}
)";

// Adds one sub-frame, weighted, into the accumulation target (additive blending).
inline constexpr const char* kAccumulateFragment = R"(
in vec3 v_ray;
uniform sampler2D u_src;
uniform float u_weight;
out vec4 o_color;
void main() { o_color = Linear(u_weight * FETCHC(texelFetch(u_src, ivec2(gl_FragCoord.xy), 0))); }
)";

// Linear exposure -> 8-bit sensor output.
inline constexpr const char* kResolveFragment = R"(
in vec3 v_ray;
uniform sampler2D u_src;
out vec4 o_color;
void main() { o_color = SensorOut(FETCHC(texelFetch(u_src, ivec2(gl_FragCoord.xy), 0))); }
)";

// Exposure blur by reprojection: every sub-frame pixel is traced back into one rendered frame
// with that frame's depth (exact camera motion, approximate at occlusion edges), averaged in
// linear light and encoded. mid_from_sub maps sub-frame camera points into the rendered one.
// The number of taps adapts to each pixel's image motion: spaced at most ~1 px along the path,
// up to GATHER_COUNT (the sub-frame count); a still pixel reads itself once.
inline constexpr const char* kGatherFragment = R"(
in vec3 v_ray;
uniform sampler2D u_src;    // rendered frame, linear
uniform sampler2D u_depth;  // its depth buffer, [0, 1]
uniform mat3 u_rot[2];      // first and last sub-frame: rendered_from_sub
uniform vec3 u_trans[2];
// Each pixel's image path over the exposure is the quadratic through its positions in the
// first (t = 0), rendered (t = u_tm) and last (t = 1) sub-frames.
uniform float u_tm;
// Denominators of the three Lagrange weights, inverted once (not divided per tap):
// 1 / tm, 1 / (tm (tm - 1)), 1 / (1 - tm).
uniform vec3 u_inv_denominators;
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform vec2 u_size;
uniform vec2 u_near_far;
out vec4 o_color;
vec2 Project(vec3 p, vec2 fallback) {
  return p.z > 0.01 ? vec2(u_intrinsics.x * p.x / p.z + u_intrinsics.z,
                           u_intrinsics.y * p.y / p.z + u_intrinsics.w) : fallback;
}
void main() {
  vec2 uv = gl_FragCoord.xy - 0.5;
  vec3 ray = vec3((uv.x - u_intrinsics.z) / u_intrinsics.x, (uv.y - u_intrinsics.w) / u_intrinsics.y, 1.0);
  float d = texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r;
  float n = u_near_far.x, f = u_near_far.y;
  float z = 2.0 * n * f / ((f + n) - (2.0 * d - 1.0) * (f - n));
  bool sky = d >= 1.0;
  vec3 p = sky ? ray : z * ray;
  float w = sky ? 0.0 : 1.0;
  // Window coordinates (pixel centre + 0.5); nearest taps: bilinear ones would add blur.
  vec2 q0 = Project(u_rot[0] * p + w * u_trans[0], uv) + 0.5;
  vec2 q2 = Project(u_rot[1] * p + w * u_trans[1], uv) + 0.5;
  vec2 q1 = uv + 0.5;
  ivec2 hi = ivec2(u_size) - 1;
  float path_px = distance(q0, q1) + distance(q1, q2);
  int taps = clamp(int(ceil(path_px)) + 1, 1, GATHER_COUNT);
  if (path_px < 0.5) taps = 1;
  // Lagrange weights of the three positions at parameter t.
  float tm = u_tm;
  float step = taps > 1 ? 1.0 / float(taps - 1) : 0.0;
  C sum = C(0.0);
  for (int k = 0; k < GATHER_COUNT; ++k) {
    if (k >= taps) break;
    float t = taps > 1 ? float(k) * step : tm;
    vec3 b = vec3((t - tm) * (t - 1.0), t * (t - 1.0), t * (t - tm)) * u_inv_denominators;
    sum += FETCHC(texelFetch(u_src, clamp(ivec2(b.x * q0 + b.y * q1 + b.z * q2), ivec2(0), hi), 0));
  }
  o_color = OUTPUT(sum / float(taps));
}
)";

// Falling rain (lines) or snow (points) in a box that travels with the camera.
inline constexpr const char* kParticleVertex = R"(
layout(location = 0) in vec4 a_seed;  // xyz in [0,1), w = 0 head / 1 tail of a rain streak
uniform mat4 u_clip_from_world;
uniform vec3 u_cam_pos;
uniform vec3 u_box;
uniform vec3 u_velocity;
uniform float u_time;
uniform float u_streak_s;
uniform float u_point_px;
uniform float u_fx;
uniform C u_base;           // radiance of a particle from ambient light
uniform int u_num_spots;
uniform vec3 u_spot_pos[2];
uniform vec3 u_spot_dir[2];
uniform C u_spot_color[2];
uniform float u_spot_cos[2];
out C v_color;
void main() {
  vec3 q = a_seed.xyz * u_box + u_velocity * u_time;
  vec3 rel = mod(q - u_cam_pos, u_box) - 0.5 * u_box;
  vec3 p = u_cam_pos + rel - a_seed.w * u_velocity * u_streak_s;
  C c = u_base;
  for (int i = 0; i < u_num_spots; ++i) {
    vec3 d = u_spot_pos[i] - p;
    float r = length(d);
    float cone = clamp((dot(-d / r, u_spot_dir[i]) - u_spot_cos[i]) / (1.0 - u_spot_cos[i]) * 2.0, 0.0, 1.0);
    c += 0.5 * u_spot_color[i] * cone / (1.0 + r * r);
  }
  v_color = c;
  gl_Position = u_clip_from_world * vec4(p, 1.0);
  gl_PointSize = clamp(u_point_px * u_fx / max(gl_Position.w, 0.1), 1.0, 6.0);
}
)";

inline constexpr const char* kParticleFragment = R"(
in C v_color;
uniform float u_alpha;
out vec4 o_color;
void main() { o_color = vec4(OUTPUT(v_color).rgb, u_alpha); }
)";

// Metric depth along the optical axis, for RenderDepth.
inline constexpr const char* kDepthVertex = R"(
layout(location = 0) in vec3 a_pos;
uniform mat4 u_clip_from_world;
uniform vec3 u_cam_pos;
uniform vec3 u_cam_z;
out float v_z;
void main() {
  v_z = dot(a_pos - u_cam_pos, u_cam_z);
  gl_Position = u_clip_from_world * vec4(a_pos, 1.0);
}
)";
inline constexpr const char* kDepthFragment = R"(
in float v_z;
out vec4 o_color;
void main() { o_color = vec4(v_z, 0.0, 0.0, 1.0); }
)";

}  // namespace abslam::sim::shaders
