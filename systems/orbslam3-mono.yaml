# ORB-SLAM3 v1.0, monocular, through its EuRoC example program (docs/systems.md).
#
# Build it headless, with the viewer off:
#   git clone https://github.com/UZ-SLAMLab/ORB_SLAM3 && cd ORB_SLAM3
#   In Examples/Monocular/mono_euroc.cc the System is made with `true` as its last argument
#   (bUseViewer); change it to `false`, so that no window is opened and no display is needed.
#   Then ./build.sh (Pangolin, OpenCV and Eigen must be installed; Pangolin is still linked).
#   export ORBSLAM3_DIR=$PWD ORBSLAM3_VOCAB=$PWD/Vocabulary/ORBvoc.txt   (unpack ORBvoc.txt.tar.gz)
#
# What it gets:
#   {calib}      the sequence's calib.yaml, ORB-SLAM3 settings with File.version "1.0":
#                Camera.type PinHole, Camera1.fx/fy/cx/cy, Camera.width/height/fps/RGB,
#                ORBextractor.nFeatures/scaleFactor/nLevels/iniThFAST/minThFAST, IMU.* (unused
#                in monocular) and Viewer.*. For a KITTI or TUM folder the harness writes one
#                into the run folder from the folder's calibration (with Camera1.k1/k2/p1/p2).
#   {euroc_dir}  a folder with mav0/cam0/data/<ns>.png: the sequence itself for this project's
#                folders, links to the images for a KITTI or TUM folder (mono_euroc reads
#                SEQ/mav0/cam0/data/<line of the times file>.png).
#   {times_file} ORB-SLAM3's times file, one ns stamp per line (timestamps_ns.txt, or written).
# It writes f_traj.txt (every frame; SaveTrajectoryEuRoC: TUM-shaped, ns timestamps) and
# kf_traj.txt (keyframes) into its working folder. It often crashes at shutdown after saving:
# such a run is `ok_nonzero_exit`.
name: orbslam3-mono
description: ORB-SLAM3 v1.0 monocular, EuRoC example binary, viewer off
argv: ["${ORBSLAM3_DIR}/Examples/Monocular/mono_euroc", "${ORBSLAM3_VOCAB}", "{calib}",
       "{euroc_dir}", "{times_file}", "traj"]
env: {DISPLAY: ""}
output:
  path: "f_traj.txt"
  format: tum
  time_unit: auto        # ns in practice (SaveTrajectoryEuRoC)
  quaternion: xyzw
  poses: frames
timeout_s: 900
repeats: 3               # monocular ORB-SLAM3 is not deterministic (threads, RANSAC seeds)
deterministic: false
