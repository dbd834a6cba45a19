#pragma once
// Run-time CPU dispatch for the sim's vector kernels. The build targets baseline x86-64
// (SSE2); kernels marked YOLOTAG_SIM_TARGET_AVX2 are compiled for AVX2 as well and called only
// where cpu_has_avx2() says the CPU runs them. Every such kernel computes exactly what its
// baseline path does (integer arithmetic, or the same float operations in the same order).
// YOLOTAG_SIM_NO_AVX2=1 in the environment keeps to the baseline paths (the tests run both).

#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define YOLOTAG_SIM_HAVE_AVX2 1
#define YOLOTAG_SIM_TARGET_AVX2 __attribute__((target("avx2")))

namespace yolotag::sim {
inline bool cpu_has_avx2() {
  static const bool has = [] {
    __builtin_cpu_init();  // harmless after start-up, needed if first called from a constructor
    const char* off = std::getenv("YOLOTAG_SIM_NO_AVX2");
    return __builtin_cpu_supports("avx2") && !(off && std::strcmp(off, "1") == 0);
  }();
  return has;
}
}  // namespace yolotag::sim
#endif
