# Scene "street": the town's street at a residential street's density: houses in an
# unbroken row with window frames, sills and ledges in relief, cars parked along both kerbs,
# fences, garden walls and hedges in front of the houses, bins and bicycles on the pavement.
# Written by tools/make_scenes. Cars, trees, poles and lamps are scenes/town's files. Asset
# frame and levels of detail as scenes/town/scene.yaml. clearance_m keeps every footprint
# 0.2 m beyond the road edge, bends included.
name: street
clearance_m: 0.2
assets:
  building_0: building_0.obj
  building_1: building_1.obj
  building_2: building_2.obj
  building_3: building_3.obj
  car_0: [../town/car_0.obj, ../town/car_0_mid.obj, ../town/car_0_far.obj]
  car_1: [../town/car_1.obj, ../town/car_1_mid.obj, ../town/car_1_far.obj]
  car_2: [../town/car_2.obj, ../town/car_2_mid.obj, ../town/car_2_far.obj]
  car_3: [../town/car_3.obj, ../town/car_3_mid.obj, ../town/car_3_far.obj]
  tree_0: [../town/tree_0.obj, ../town/tree_0.obj, ../town/tree_0_far.obj]
  tree_1: [../town/tree_1.obj, ../town/tree_1.obj, ../town/tree_1_far.obj]
  sign_0: [../town/sign_pole_0.obj, ../town/sign_pole_0_far.obj]
  sign_1: [../town/sign_pole_1.obj, ../town/sign_pole_1_far.obj]
  sign_2: [../town/sign_pole_2.obj, ../town/sign_pole_2_far.obj]
  sign_3: [../town/sign_pole_3.obj, ../town/sign_pole_3_far.obj]
  lamp: [../town/lamp.obj, ../town/lamp_far.obj]
  bollard: [../town/bollard.obj, ../town/bollard_far.obj]
  fence: [fence.obj, fence_far.obj]
  garden_wall: [garden_wall.obj, garden_wall_far.obj]
  hedge_0: hedge_0.obj
  hedge_1: hedge_1.obj
  bin_0: bin_0.obj
  bin_1: bin_1.obj
  bicycle: bicycle.obj
rows:
  - {assets: [building_0, building_1, building_2, building_3], side: both, offset_m: 5.5, spacing_m: 14.5, probability: 1.0}
  - {assets: [car_0, car_1, car_2, car_3], side: both, offset_m: 1.4, spacing_m: 5.8, jitter_m: 0.6, probability: 0.85, yaw_jitter_deg: 2}
  - {assets: [fence, garden_wall, hedge_0, hedge_1], side: both, offset_m: 3.8, spacing_m: 4.05, probability: 0.9}
  - {assets: [bin_0, bin_1, bicycle], side: both, offset_m: 2.9, spacing_m: 7, jitter_m: 2, probability: 0.45, yaw_jitter_deg: 8}
  - {assets: [tree_0, tree_1], side: both, offset_m: 2.7, spacing_m: 15, jitter_m: 3, probability: 0.6}
  - {assets: [sign_0, sign_1, sign_2, sign_3], side: both, offset_m: 0.5, spacing_m: 22, jitter_m: 6, probability: 0.8}
  - {assets: [bollard], side: both, offset_m: 0.35, spacing_m: 6, jitter_m: 1, probability: 0.35}
lamps: {asset: lamp, spacing_m: 28, offset_m: 0.5, height_m: 6.0, head_out_m: 1.2, color: [16, 14, 10], range_m: 25}
