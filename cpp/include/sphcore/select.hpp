// Branch-free scalar selects for the pair loops.
//
// Written as plain `c ? x : 0`, GCC turns these into data-dependent jumps: it sees that the
// product a kernel builds from max(3 - q, 0) is zero on one side and branches around it, and it
// branches on the periodic wrap's comparisons. Inside a pair loop over a disordered neighbour
// list those jumps are mispredicted often. On x86 the SSE2 forms below are single max / compare
// + and instructions that the compiler cannot see through, so it keeps them as selects; other
// targets get the plain expression. Both give the same bits: max(x, 0) is x or +0, and a masked
// value is the value or +0.
#pragma once
#include "types.hpp"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sphcore {

// max(x, 0).
inline Real relu(Real x) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd()));
#else
  return x > 0 ? x : Real(0);
#endif
}

// max(c - x, 0). As one expression the compiler may fuse the product that computed x into
// the subtraction (an FMA on -march=native), which changes the last bit; this keeps x rounded.
inline Real relu_sub(Real c, Real x) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_sub_sd(_mm_set_sd(c), _mm_set_sd(x)), _mm_setzero_pd()));
#else
  return relu(c - x);
#endif
}

// a > b ? v : 0.
inline Real select_gt(Real a, Real b, Real v) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_and_pd(_mm_cmpgt_sd(_mm_set_sd(a), _mm_set_sd(b)), _mm_set_sd(v)));
#else
  return a > b ? v : Real(0);
#endif
}

// a b + c d with both products rounded (no FMA contraction), as the compiler formed it when it
// was free to reassociate (it vectorised the two products).
inline Real dot2(Real a, Real b, Real c, Real d) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_add_sd(_mm_mul_sd(_mm_set_sd(c), _mm_set_sd(d)), _mm_mul_sd(_mm_set_sd(a), _mm_set_sd(b))));
#else
  const Real ab = a * b, cd = c * d;
  return cd + ab;
#endif
}

}  // namespace sphcore
