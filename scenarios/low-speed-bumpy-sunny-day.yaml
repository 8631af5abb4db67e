# Paper situation "low speed, bumpy, sunny day": a small ground robot at 1.5 m/s on a
# continuously rough path (1.5 cm, ~0.8 m wavelength) with a low camera on a vibrating mount.
name: low-speed-bumpy-sunny-day
seed: 0
duration_s: 20
scene: campus
vehicle: {preset: robot, speed_mps: 1.5}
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
  mount: {forward_m: 0.3, up_m: 0.45, pitch_deg: -8}
  exposure_ms: 8
road:
  route: [[0, 0], [20, 0], [35, 4], [55, 3]]
  width_m: 3.5
  roughness: {amplitude_m: 0.015, wavelength_m: 0.8}
  bumps:
    - {at_m: 12, height_m: 0.03, length_m: 0.3}
    - {at_m: 24, height_m: 0.03, length_m: 0.3}
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.3, freq_hz: 15}
conditions: {time: day, weather: clear}
