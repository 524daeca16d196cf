#pragma once
// While a DenormalsAsZero lives, the calling thread's floating point treats
// denormal (subnormal) inputs and results as zero (x86 SSE: the MXCSR's DAZ
// and FTZ bits); its destructor puts the previous mode back. A trained
// network's activations can hold values below 1e-38, and each costs the
// CPU a slow path: the shipped network's forward ran 9.1 ms a camera with
// them and 6.6 ms without (build/bench/bench_backbone). The change to any
// value is below 1.2e-38. Elsewhere than x86 it does nothing.

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace actformer {

class DenormalsAsZero {
 public:
#if defined(__SSE2__)
  static constexpr unsigned kBits = 0x8040;  // FTZ (bit 15) and DAZ (bit 6)
  DenormalsAsZero() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kBits); }
  ~DenormalsAsZero() { _mm_setcsr(saved_); }
#else
  DenormalsAsZero() = default;
#endif
  DenormalsAsZero(const DenormalsAsZero&) = delete;
  DenormalsAsZero& operator=(const DenormalsAsZero&) = delete;

 private:
#if defined(__SSE2__)
  unsigned saved_;
#endif
};

}  // namespace actformer
