# Town loop: a car at 9 m/s drives about 1.3 laps of a closed ~490 m route round town blocks
# (four rounded corners and a kink), over five speed bumps, clear day. The route comes back
# to its start, so loop closing can correct the drift of the first lap.
name: town-loop
seed: 0
duration_s: 71
scene: town
vehicle: {preset: car, speed_mps: 9}
camera:
  # The renderer's own sensor model, as in default.yaml: the loop test is about drift and
  # place recognition on the frames of the other town drives.
  preset: none
  width: 640
  height: 480
  hfov_deg: 90
  fps: 30
  mount: {forward_m: 0.5, up_m: 1.6, pitch_deg: -5}
  exposure_ms: 5
  noise_sigma: 1.0
road:
  route: [[0, 0], [90, 0], [125, 8], [140, 35], [140, 80], [125, 105], [90, 112], [40, 106],
          [0, 112], [-28, 100], [-38, 60], [-30, 18]]
  closed: true
  width_m: 7
  roughness: {amplitude_m: 0.003, wavelength_m: 3.0}
  bumps:
    - {at_m: 60, height_m: 0.08, length_m: 0.5}
    - {at_m: 160, height_m: 0.10, length_m: 0.6}
    - {at_m: 250, height_m: 0.09, length_m: 0.5}
    - {at_m: 330, height_m: 0.10, length_m: 0.5}
    - {at_m: 420, height_m: 0.08, length_m: 0.5}
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.5, freq_hz: 15}
conditions: {time: day, weather: clear}
