%YAML:1.0
Camera.fx: "abc"
ORBextractor.nFeatures: 1.5
Camera.width: -4
