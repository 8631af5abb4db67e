# Paper situation "low speed, bumpy, sunny night": a small ground robot at 1.5 m/s on a
# continuously rough path (1.5 cm, ~0.8 m wavelength) with a low camera on a vibrating mount. Night: 16 ms exposure.
name: low-speed-bumpy-sunny-night
seed: 0
duration_s: 20
scene: campus
vehicle: {preset: robot, speed_mps: 1.5}
camera:
  # The dashcam camera (docs/camera.md#presets): a consumer camera at night, small pixels
  # (4000 e- full well, 6 e- read noise), gain up to 8x, sRGB response, strong vignetting,
  # JPEG 85, a slow auto-exposure. The scenario keeps its 640x480, 90 deg, 30 Hz pinhole
  # geometry, a global shutter and grey frames: the SLAM models neither rolling shutter nor,
  # in the suite, a wide-angle lens, and it works in grey (colour frames render in-process,
  # not in the render worker processes); the bumps are what is tested.
  preset: dashcam
  width: 640
  height: 480
  hfov_deg: 90
  fps: 30
  rolling_shutter_ms: 0
  distortion: {model: pinhole}
  colour: false
  mount: {forward_m: 0.3, up_m: 0.45, pitch_deg: -8}
  exposure_ms: 16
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
conditions: {time: night, weather: clear}
