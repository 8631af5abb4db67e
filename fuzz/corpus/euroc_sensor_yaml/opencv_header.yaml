%YAML:1.0
intrinsics: [1, 2, 3, 4]
resolution: [1e12, -1]
distortion_model: none
