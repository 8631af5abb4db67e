// libFuzzer target: ABSLAM_FUZZ_ENTRY names one function of fuzz/fuzz_entry.h (set by CMake).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return abslam::fuzz::ABSLAM_FUZZ_ENTRY(data, size);
}
