// Population count of a 64-bit word by the SWAR bit trick: the build targets plain x86-64
// (no -mpopcnt), where __builtin_popcountll becomes a call into libgcc; this inlines to a dozen
// integer operations. Exact, so every caller's results are the same bytes either way.
#pragma once

#include <cstdint>

// Loops bound by Hamming distances carry this: GCC compiles a popcnt clone of the function,
// picked at load time when the CPU has the instruction, and turns Popcount64 there into it
// (the baseline x86-64 target has no popcnt; no -march=native). Same results on either clone.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ABSLAM_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define ABSLAM_POPCNT_CLONES
#endif

namespace abslam {

inline int Popcount64(uint64_t v) {
  v = v - ((v >> 1) & 0x5555555555555555ULL);
  v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<int>((v * 0x0101010101010101ULL) >> 56);
}

}  // namespace abslam
