# Campus loop: the small ground robot at 2 m/s drives about 1.2 laps of a closed ~133 m path
# round a campus lawn, on a continuously rough surface (1.5 cm, ~0.8 m wavelength) with small
# bumps, a low camera on a vibrating mount, clear day.
name: campus-loop
seed: 0
duration_s: 82
scene: campus
vehicle: {preset: robot, speed_mps: 2.0}
camera:
  # The renderer's own sensor model, as in default.yaml: the loop test is about drift and
  # place recognition, on the campus frames.
  preset: none
  mount: {forward_m: 0.3, up_m: 0.45, pitch_deg: -8}
  exposure_ms: 8
road:
  route: [[0, 0], [30, 0], [40, 5], [42, 15], [36, 24], [22, 27], [6, 26], [-6, 22], [-10, 12],
          [-7, 3]]
  closed: true
  width_m: 3.5
  roughness: {amplitude_m: 0.015, wavelength_m: 0.8}
  bumps:
    - {at_m: 15, height_m: 0.03, length_m: 0.3}
    - {at_m: 50, height_m: 0.03, length_m: 0.3}
    - {at_m: 85, height_m: 0.03, length_m: 0.3}
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.3, freq_hz: 15}
conditions: {time: day, weather: clear}
