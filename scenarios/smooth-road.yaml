# Control case: the default drive with no bumps and no roughness.
name: smooth-road
seed: 0
duration_s: 20
scene: town
vehicle: {preset: car, speed_mps: 10}
camera:
  # The renderer's own sensor model, as in default.yaml: a control differs from it only in
  # the road.
  preset: none
road:
  route: [[0, 0], [80, 0], [150, 12], [220, 10], [270, -8]]
  width_m: 7
  roughness: {amplitude_m: 0.0, wavelength_m: 2.0}
  bumps: []
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.0, freq_hz: 12}
conditions: {time: day, weather: clear}
