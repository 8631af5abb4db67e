# Three right-angle corners of ~15 m radius: fast yaw, the driver slows to ~7-8 m/s in them.
name: sharp-turns
seed: 0
duration_s: 20
scene: town
vehicle: {preset: car, speed_mps: 9}
camera:
  # The renderer's own sensor model, as in default.yaml: fast rotation is the only difference.
  preset: none
road:
  route: [[0, 0], [50, 0], [62, 3], [68, 12], [70, 25], [70, 60], [73, 72], [82, 78], [95, 80],
          [140, 80], [152, 77], [158, 68], [160, 55], [160, 20]]
  width_m: 7
  roughness: {amplitude_m: 0.0, wavelength_m: 2.0}
  bumps: []
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.0, freq_hz: 12}
conditions: {time: day, weather: clear}
