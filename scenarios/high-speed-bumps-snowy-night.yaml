# Paper situation "high speed, bumps, snowy night": a car at 12 m/s over a series of nine
# 8-10 cm speed bumps every 25 m, light surface roughness, mount vibration, snow. Night: 16 ms exposure.
name: high-speed-bumps-snowy-night
seed: 0
duration_s: 20
scene: town
vehicle: {preset: car, speed_mps: 12}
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
  exposure_ms: 16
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
conditions: {time: night, weather: snow}
