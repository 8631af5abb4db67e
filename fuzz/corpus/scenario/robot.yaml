name: robot-curve-3
seed: 7
duration_s: 2.5
vehicle: {preset: robot, speed_mps: 1.5}
camera: {width: 320, height: 240, fps: 20, exposure_ms: 0, rolling_shutter_ms: 10}
road:
  route: [[0, 0], [30, 5], [60, -5], [90, 0]]
  roughness: {amplitude_m: 0.02, wavelength_m: 0.7}
  bumps: []
shake: {scale: 2.5, mount_vibration: {amplitude_deg: 0.3, freq_hz: 25}}
imu: {rate_hz: 400, noise: true}
conditions: {time: day, weather: rain}
