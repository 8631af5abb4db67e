#include "slam/util/error.h"

namespace abslam {

void Require(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

}  // namespace abslam
