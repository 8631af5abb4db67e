// The files of the camera model in a sequence folder: the lens in calib.yaml (ORB-SLAM3 keys
// Camera1.k1 ... for radtan, Camera.type "KannalaBrandt8" for equidistant) and in EuRoC's
// mav0/cam0/sensor.yaml; the exposure of every frame (mav0/cam0/exposure.csv and a DSO-style
// times.txt); DSO's photometric calibration (pcalib.txt, vignette.png). With the model off
// (SequenceMeta defaults) the lens lines are those of a pinhole and no file is added.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/writer/sequence_writer.h"

namespace abslam::sim {

// `Camera.type: ...` line of calib.yaml.
std::string CalibCameraType(const SequenceMeta& meta);
// Camera1.k1 ... lines of calib.yaml (empty for a pinhole).
std::string CalibDistortion(const SequenceMeta& meta);
// distortion_model and distortion_coefficients lines of sensor.yaml.
std::string CameraSensorDistortion(const SequenceMeta& meta);
// "#timestamp [ns],exposure [ns],gain" and one line per frame.
std::string ExposureCsv(const SequenceMeta& meta);
// DSO's times.txt: "<image name> <seconds> <exposure ms>" per frame.
std::string DsoTimesTxt(const SequenceMeta& meta);
// (relative path, content) of the added files; empty with the model off.
std::vector<std::pair<std::string, std::string>> CameraModelFiles(const SequenceMeta& meta);

}  // namespace abslam::sim
