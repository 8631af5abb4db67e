# DSO (Direct Sparse Odometry, Engel et al.), monocular, through its dso_dataset program
# (docs/systems.md).
#
# Build it: git clone https://github.com/JakobEngel/dso && cd dso && mkdir build && cd build
#   && cmake .. && make -j; export DSO_DIR=<the dso folder>. Pangolin is optional; nogui=1 below
#   keeps it off either way.
#
# calibration: {format: dso} makes the harness write, into each run folder, dso/camera.txt
# ("Pinhole fx fy cx cy 0", the image size, "none", the output size), dso/images/ (links to the
# frames, 000000.png ...) and dso/times.txt ("index timestamp_s" per line) beside it, where
# dso_dataset looks for it. {calib} is then dso/camera.txt and {images_dir} dso/images.
# mode=1: no photometric calibration (the generated images have none). DSO writes result.txt
# (TUM, seconds, every frame it tracked) into its working folder when it ends.
name: dso
description: DSO monocular, dso_dataset, no GUI, no photometric calibration
argv: ["${DSO_DIR}/build/bin/dso_dataset", "files={images_dir}", "calib={calib}", "preset=0",
       "mode=1", "nogui=1", "quiet=1", "nolog=1", "sampleoutput=0"]
env: {DISPLAY: ""}
calibration:
  format: dso
output:
  path: "result.txt"
  format: tum
  time_unit: s
  quaternion: xyzw
  poses: frames
timeout_s: 900
repeats: 3               # DSO's mapping thread makes runs differ
deterministic: false
