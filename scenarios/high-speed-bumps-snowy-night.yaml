# Paper situation "high speed, bumps, snowy night": a car at 12 m/s over a series of nine
# 8-10 cm speed bumps every 25 m, light surface roughness, mount vibration, snow. Night: 16 ms exposure.
name: high-speed-bumps-snowy-night
seed: 0
duration_s: 20
scene: town
vehicle: {preset: car, speed_mps: 12}
camera:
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
