# Scene "town": a street lined with buildings (facades, windows, doors, shop signs),
# parked cars, trees, sign poles, bollards and street lamps. Written by tools/make_scenes.
# Asset frame: z up, +y faces the road, x along the road. An asset listed with several meshes
# has levels of detail (nearer than 20 m, to 60 m, beyond). Rows are placed on any route from
# the scenario seed (sim/render/scene_loader.cc); offsets are metres beyond the road edge.
name: town
assets:
  building_0: building_0.obj
  building_1: building_1.obj
  building_2: building_2.obj
  building_3: building_3.obj
  car_0: [car_0.obj, car_0_mid.obj, car_0_far.obj]
  car_1: [car_1.obj, car_1_mid.obj, car_1_far.obj]
  car_2: [car_2.obj, car_2_mid.obj, car_2_far.obj]
  car_3: [car_3.obj, car_3_mid.obj, car_3_far.obj]
  tree_0: [tree_0.obj, tree_0.obj, tree_0_far.obj]
  tree_1: [tree_1.obj, tree_1.obj, tree_1_far.obj]
  sign_0: [sign_pole_0.obj, sign_pole_0_far.obj]
  sign_1: [sign_pole_1.obj, sign_pole_1_far.obj]
  sign_2: [sign_pole_2.obj, sign_pole_2_far.obj]
  sign_3: [sign_pole_3.obj, sign_pole_3_far.obj]
  lamp: [lamp.obj, lamp_far.obj]
  bollard: [bollard.obj, bollard_far.obj]
rows:
  - {assets: [building_0, building_1, building_2, building_3], side: both, offset_m: 5.5, spacing_m: 14.5, probability: 0.95}
  - {assets: [car_0, car_1, car_2, car_3], side: both, offset_m: 1.4, spacing_m: 8.5, jitter_m: 1.5, probability: 0.5, yaw_jitter_deg: 3}
  - {assets: [tree_0, tree_1], side: both, offset_m: 3.4, spacing_m: 15, jitter_m: 3, probability: 0.75}
  - {assets: [sign_0, sign_1, sign_2, sign_3], side: both, offset_m: 0.5, spacing_m: 40, jitter_m: 8, probability: 0.8}
  - {assets: [bollard], side: both, offset_m: 0.35, spacing_m: 6, jitter_m: 1, probability: 0.35}
lamps: {asset: lamp, spacing_m: 28, offset_m: 0.5, height_m: 6.0, head_out_m: 1.2, color: [16, 14, 10], range_m: 25}
