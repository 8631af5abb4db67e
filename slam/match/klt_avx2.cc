// The KLT kernel for CPUs with AVX2 (compiled with -mavx2).
#define KLT_KERNEL_NS klt_avx2
#include "slam/match/klt_kernel.h"
