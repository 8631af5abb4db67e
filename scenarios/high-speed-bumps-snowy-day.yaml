# Paper situation "high speed, bumps, snowy day": a car at 12 m/s over a series of nine
# 8-10 cm speed bumps every 25 m, light surface roughness, mount vibration, snow.
name: high-speed-bumps-snowy-day
seed: 0
duration_s: 20
scene: town
vehicle: {preset: car, speed_mps: 12}
camera:
  # The kitti-like camera (docs/camera.md#presets): a real daylight camera's noise, response,
  # vignetting, lens blur and auto-exposure, fitted to the KITTI clip. The scenario keeps its
  # own 640x480, 90 deg, 30 Hz geometry: the bumps and the shake are the test, the camera
  # should be a real one.
  preset: kitti-like
  width: 640
  height: 480
  hfov_deg: 90
  fps: 30
  exposure_ms: 8
road:
  route: [[0, 0], [100, 0], [180, 10], [260, 8], [310, -5]]
  width_m: 7
  roughness: {amplitude_m: 0.004, wavelength_m: 5.0}
  bumps:
    - {at_m: 30, height_m: 0.10, length_m: 0.6}
    - {at_m: 55, height_m: 0.08, length_m: 0.9}
    - {at_m: 80, height_m: 0.10, length_m: 0.6}
    - {at_m: 105, height_m: 0.09, length_m: 0.6}
    - {at_m: 130, height_m: 0.10, length_m: 0.9}
    - {at_m: 155, height_m: 0.08, length_m: 0.6}
    - {at_m: 180, height_m: 0.10, length_m: 0.6}
    - {at_m: 205, height_m: 0.09, length_m: 0.9}
    - {at_m: 230, height_m: 0.10, length_m: 0.6}
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.3, freq_hz: 12}
conditions: {time: day, weather: snow}
