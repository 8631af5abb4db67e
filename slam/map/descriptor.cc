// The brute-force nearest-two scan over packed descriptors (descriptor.h).
#include "slam/map/descriptor.h"

namespace abslam {

ABSLAM_POPCNT_CLONES
BestTwoDistances NearestTwo(const uint8_t* query, const uint8_t* rows, int n) {
  BestTwoDistances nn;
  for (int j = 0; j < n; ++j) nn.Offer(HammingDistance256(query, rows + 32 * j), j);
  return nn;
}

}  // namespace abslam
