# Scene "campus": paths for a ground robot with walls, hedges, benches, lawns, bike racks,
# trees, lamps and office buildings set back. Written by tools/make_scenes.
# Asset frame: z up, +y faces the road, x along the road; offsets in metres beyond the edge.
# An asset listed with several meshes has levels of detail (nearer than 20 m, to 60 m, beyond).
name: campus
assets:
  wall: wall.obj
  hedge: hedge.obj
  bench: bench.obj
  bike_rack: bike_rack.obj
  lawn: lawn.obj
  office_0: office_0.obj
  office_1: office_1.obj
  tree_0: [tree_0.obj, tree_0.obj, tree_0_far.obj]
  tree_1: [tree_1.obj, tree_1.obj, tree_1_far.obj]
  lamp: [lamp.obj, lamp_far.obj]
rows:
  - {assets: [lawn], side: both, offset_m: 2.2, spacing_m: 10.2, probability: 0.9}
  - {assets: [hedge], side: both, offset_m: 0.6, spacing_m: 4.3, probability: 0.65}
  - {assets: [bench], side: left, offset_m: 2.4, spacing_m: 17, jitter_m: 3, probability: 0.8}
  - {assets: [bike_rack], side: right, offset_m: 2.6, spacing_m: 23, jitter_m: 4, probability: 0.8}
  - {assets: [wall], side: both, offset_m: 7.6, spacing_m: 6.2, probability: 0.7}
  - {assets: [tree_0, tree_1], side: both, offset_m: 5.0, spacing_m: 11, jitter_m: 3, probability: 0.8}
  - {assets: [office_0, office_1], side: both, offset_m: 13, spacing_m: 28, jitter_m: 2, probability: 0.85}
lamps: {asset: lamp, spacing_m: 24, offset_m: 0.3, height_m: 4.5, head_out_m: 1.2, color: [12, 11, 9], range_m: 20}
