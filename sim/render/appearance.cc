#include "sim/render/appearance.h"

#include <cmath>
#include <random>

#include "slam/util/error.h"

namespace abslam::sim {

Appearance AppearanceFor(const std::string& time_of_day, const std::string& weather,
                         uint64_t seed) {
  Require(time_of_day == "day" || time_of_day == "night",
          "conditions.time: expected day | night, got '" + time_of_day + "'");
  Require(weather == "clear" || weather == "rain" || weather == "snow",
          "conditions.weather: expected clear | rain | snow, got '" + weather + "'");
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 17);
  std::uniform_real_distribution<float> uni(0.f, 1.f);
  Appearance a;
  Lighting& l = a.lighting;
  // Sun: elevation 35-55 deg, azimuth anywhere; seeded.
  const float azimuth = 6.2831853f * uni(rng);
  const float elevation = (35.f + 20.f * uni(rng)) * 3.14159265f / 180.f;
  l.sun_direction = Eigen::Vector3f(std::cos(elevation) * std::cos(azimuth),
                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  l.sun_color = {2.6f, 2.45f, 2.2f};
  l.ambient = {0.42f, 0.46f, 0.55f};
  l.sky_zenith = {0.18f, 0.36f, 0.80f};
  l.sky_horizon = {0.70f, 0.80f, 0.92f};
  l.fog_color = {0.70f, 0.76f, 0.85f};
  l.fog_density = 0.002f;
  l.exposure_gain = 0.55f;
  a.full_well_electrons = 8000.f;

  if (weather == "rain") {
    l.sun_color *= 0.25f;  // overcast
    l.ambient = {0.55f, 0.57f, 0.62f};
    l.sky_zenith = {0.42f, 0.44f, 0.48f};
    l.sky_horizon = {0.58f, 0.60f, 0.63f};
    l.fog_color = {0.50f, 0.52f, 0.55f};
    l.fog_density = 0.012f;
    l.exposure_gain = 0.75f;
    a.wetness = 1.0f;
    a.particles = ParticleKind::kRain;
    a.particle_count = 3000;
    a.particle_speed_mps = 7.0f;
    a.contrast = 0.85f;
  } else if (weather == "snow") {
    l.sun_color *= 0.35f;
    l.ambient = {0.62f, 0.64f, 0.70f};
    l.sky_zenith = {0.62f, 0.64f, 0.68f};
    l.sky_horizon = {0.80f, 0.81f, 0.84f};
    l.fog_color = {0.78f, 0.79f, 0.82f};
    l.fog_density = 0.018f;
    l.exposure_gain = 0.55f;
    a.snow_cover = 1.0f;
    a.particles = ParticleKind::kSnow;
    a.particle_count = 4000;
    a.particle_speed_mps = 1.2f;
    a.contrast = 0.95f;
  }

  if (time_of_day == "night") {
    a.night = true;
    l.sun_color = Eigen::Vector3f::Zero();
    l.ambient = Eigen::Vector3f(0.010f, 0.011f, 0.016f);
    l.sky_zenith = {0.002f, 0.003f, 0.008f};
    l.sky_horizon = {0.012f, 0.012f, 0.018f};  // light pollution near the horizon
    l.fog_color = weather == "clear" ? Eigen::Vector3f(0.01f, 0.01f, 0.014f)
                                     : Eigen::Vector3f(0.03f, 0.03f, 0.035f);
    a.headlights = true;
    a.street_lamps = true;
    a.exposure_factor = 2.0f;
    a.auto_exposure = true;
    a.target_mean = 0.045f;
    a.max_gain = 24.f;
    a.full_well_electrons = 8000.f;
    a.vignetting = 0.3f;
    // Low-beam headlights: about 0.75 m below and 0.4 m behind a roof camera, 0.7 m to the sides.
    for (float side : {-0.7f, 0.7f}) {
      SpotLight s;
      s.position_in_cam = {side, 0.85f, -0.4f};
      s.direction_in_cam = Eigen::Vector3f(0.f, 0.09f, 1.f).normalized();
      s.color = {38.f, 36.f, 32.f};
      s.cos_cutoff = std::cos(0.45f);
      s.range_m = 60.f;
      l.spot_lights.push_back(s);
    }
  }
  return a;
}

}  // namespace abslam::sim
