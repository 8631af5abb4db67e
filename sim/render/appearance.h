// How the `conditions` of a scenario (time of day, weather) look: lights, sky, fog, wetness,
// snow cover, falling particles and the camera's exposure control. Colours are linear RGB,
// directions in the world frame (z up).
#pragma once

#include <cstdint>
#include <string>

#include "sim/render/render_types.h"

namespace abslam::sim {

enum class ParticleKind { kNone, kRain, kSnow };

// What a weather does to the surfaces and the air besides the light: wetness, snow cover,
// falling particles, contrast.
struct WeatherEffects {
  float wetness = 0.0f;     // 0 dry .. 1 soaked: darker albedo, specular sheen
  float snow_cover = 0.0f;  // 0 none .. 1 full white cover on up-facing surfaces
  ParticleKind particles = ParticleKind::kNone;
  int particle_count = 0;        // in a box around the camera
  float particle_speed_mps = 0;  // fall speed
  float contrast = 1.0f;         // < 1 pulls the image towards its mean (rain)
};

// The renderer's own sensor: exposure control, shot noise and falloff.
struct ExposureControl {
  bool auto_exposure = false;  // night: gain chosen from the frame, up to max_gain
  float target_mean = 0.18f;   // linear mean the auto exposure aims at
  float max_gain = 1.0f;
  float full_well_electrons = 6000.f;  // electrons at linear 1.0 before gain: shot noise scale
  float vignetting = 0.2f;             // relative darkening at the image corner
  // A camera's auto exposure opens the shutter longer at night: the generator multiplies
  // camera.exposure_ms by this (SceneRenderer::exposure_factor()), so night frames blur more.
  float exposure_factor = 1.0f;
};

struct Appearance {
  Lighting lighting;
  bool night = false;
  WeatherEffects weather;
  ExposureControl exposure;
  bool headlights = false;
  bool street_lamps = false;
  // The sun casts shadows (a shadow map around the camera, gl_passes.cc); day only.
  bool sun_shadows = false;
};

// Throws InputError for an unknown time of day or weather. The seed picks small variations
// (sun azimuth, haze) so that every scenario is deterministic.
Appearance AppearanceFor(const std::string& time_of_day, const std::string& weather, uint64_t seed);

}  // namespace abslam::sim
