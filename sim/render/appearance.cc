#include "sim/render/appearance.h"

#include <cmath>
#include <random>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

// What a weather changes of a clear day: how much sun gets through the clouds, the sky and the
// air, the surfaces, and what falls.
struct Weather {
  float sun_factor;
  Sky sky;
  WeatherEffects effects;
};

// Overcast with rain: wet surfaces, falling streaks, lower contrast.
const Weather kRain = {
    0.25f,  // sun_factor
    {
        {0.55f, 0.57f, 0.62f},  // ambient
        {0.42f, 0.44f, 0.48f},  // zenith
        {0.58f, 0.60f, 0.63f},  // horizon
        {0.50f, 0.52f, 0.55f},  // fog_color
        0.012f,                 // fog_density
        0.75f,                  // exposure_gain
    },
    {
        1.0f,                 // wetness
        0.0f,                 // snow_cover
        ParticleKind::kRain,  // particles
        3000,                 // particle_count
        7.0f,                 // particle_speed_mps
        0.85f,                // contrast
    },
};
// Snowfall: white cover on up-facing surfaces, slow flakes, denser fog.
const Weather kSnow = {
    0.35f,  // sun_factor
    {
        {0.62f, 0.64f, 0.70f},  // ambient
        {0.62f, 0.64f, 0.68f},  // zenith
        {0.80f, 0.81f, 0.84f},  // horizon
        {0.78f, 0.79f, 0.82f},  // fog_color
        0.018f,                 // fog_density
        0.55f,                  // exposure_gain
    },
    {
        0.0f,                 // wetness
        1.0f,                 // snow_cover
        ParticleKind::kSnow,  // particles
        4000,                 // particle_count
        1.2f,                 // particle_speed_mps
        0.95f,                // contrast
    },
};

// A clear day's sky and air.
const Sky kClearDay = {
    {0.42f, 0.46f, 0.55f},  // ambient
    {0.18f, 0.36f, 0.80f},  // zenith
    {0.70f, 0.80f, 0.92f},  // horizon
    {0.70f, 0.76f, 0.85f},  // fog_color
    0.002f,                 // fog_density
    0.55f,                  // exposure_gain
};

// Night: the gain follows the frame (up to 24x) towards a dark mean, and the shutter opens
// twice as long.
const ExposureControl kNightExposure = {
    true,    // auto_exposure
    0.045f,  // target_mean
    24.f,    // max_gain
    8000.f,  // full_well_electrons
    0.3f,    // vignetting
    2.0f,    // exposure_factor
};

void ApplyWeather(const Weather& w, Appearance* a) {
  a->lighting.sun_color *= w.sun_factor;
  a->lighting.sky = w.sky;
  a->weather = w.effects;
}

}  // namespace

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
  l.sky = kClearDay;
  a.exposure.full_well_electrons = 8000.f;

  if (weather == "rain") ApplyWeather(kRain, &a);
  if (weather == "snow") ApplyWeather(kSnow, &a);

  if (time_of_day == "night") {
    a.night = true;
    l.sun_color = Eigen::Vector3f::Zero();
    l.sky.ambient = Eigen::Vector3f(0.010f, 0.011f, 0.016f);
    l.sky.zenith = {0.002f, 0.003f, 0.008f};
    l.sky.horizon = {0.012f, 0.012f, 0.018f};  // light pollution near the horizon
    l.sky.fog_color = weather == "clear" ? Eigen::Vector3f(0.01f, 0.01f, 0.014f)
                                         : Eigen::Vector3f(0.03f, 0.03f, 0.035f);
    a.headlights = true;
    a.street_lamps = true;
    a.exposure = kNightExposure;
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
