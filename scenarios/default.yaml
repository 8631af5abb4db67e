# Default: a car at 10 m/s for 20 s along a gently curving town road over four 8-10 cm speed
# bumps, on a slightly worn surface (3 mm), clear day (5 ms auto exposure), camera on a
# windscreen/roof mount that vibrates (0.5 deg at 15 Hz, plus what the bumps excite).
# --shake 2 (16-20 cm bumps, 1 deg mount vibration) is the heavy case; stress sweeps shake.scale.
name: default
seed: 0
duration_s: 20
scene: town
vehicle: {preset: car, speed_mps: 10}
camera:
  # The renderer's own sensor model (docs/camera.md#presets): the reference drive of the
  # stress sweep, the demo and the short suite run, on the camera the other town drives share.
  preset: none
  width: 640
  height: 480
  hfov_deg: 90
  fps: 30
  mount: {forward_m: 0.5, up_m: 1.6, pitch_deg: -5}
  exposure_ms: 5
  noise_sigma: 1.0
road:
  route: [[0, 0], [80, 0], [150, 12], [220, 10], [270, -8]]
  width_m: 7
  roughness: {amplitude_m: 0.003, wavelength_m: 3.0}
  bumps:
    - {at_m: 40, height_m: 0.08, length_m: 0.5}
    - {at_m: 85, height_m: 0.10, length_m: 0.6}
    - {at_m: 130, height_m: 0.09, length_m: 0.5}
    - {at_m: 175, height_m: 0.10, length_m: 0.5}
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.5, freq_hz: 15}
conditions: {time: day, weather: clear}
