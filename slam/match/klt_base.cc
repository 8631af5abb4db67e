// The KLT kernel for any x86-64 CPU.
#define KLT_KERNEL_NS klt_base
#include "slam/match/klt_kernel.h"
