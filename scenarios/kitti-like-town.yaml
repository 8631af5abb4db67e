# A KITTI-like drive: the kitti-like camera (1226x370 grey, 82 deg, 10 Hz, global shutter, the
# photometric chain fitted to the KITTI clip by `abslam realism`) on a car at 8 m/s with a left
# and a right corner, as in the first 160 frames of KITTI sequence 07, under a sun that casts
# shadows, on smooth asphalt, through the street scene: the town's assets as densely as KITTI's
# residential street is lined (KITTI's street has all three); docs/camera.md.
name: kitti-like-town
seed: 0
duration_s: 16
scene: street
vehicle: {preset: car, speed_mps: 8}
camera:
  preset: kitti-like
  mount: {forward_m: 0.5, up_m: 1.65, pitch_deg: -2}
road:
  route: [[0, 0], [20, 0], [32, 4], [38, 14], [40, 28], [40, 70], [43, 82], [52, 88], [65, 90],
          [110, 90]]
  width_m: 7
  # Smooth residential asphalt: KITTI 07's road is smooth at the camera's scale (docs/camera.md).
  surface_grain: 0.35
  roughness: {amplitude_m: 0.003, wavelength_m: 3.0}
  bumps: []
shake:
  scale: 1.0
  mount_vibration: {amplitude_deg: 0.2, freq_hz: 15}
conditions: {time: day, weather: clear, shadows: true}
