// Explicit SIMD for the pair loops: one particle per vector lane.
//
// Why intrinsics (and not `#pragma omp simd` or Eigen's packet math): the pair loops run over
// several particles at once, each lane walking its own neighbour list, so every neighbour
// field is a gather with per-lane masks (a lane whose list is shorter, or whose entry lies in
// the skin, adds nothing). GCC does not vectorise such an outer loop with a variable inner trip
// count from `omp simd`, and where it vectorises the inner loop it would reorder a particle's
// sum over its neighbours. Eigen's packets have no masked gathers. A thin wrapper over
// <immintrin.h> (part of the compiler: no new dependency) keeps the arithmetic in the kernels
// and terms, which are templates on the number type and compile for `Real` and for `D` alike.
//
// Each lane sums its particle's neighbours in list order, and no lane reads another lane, so a
// particle's result does not depend on which particles share its vector or on the thread
// count.
//
// The width is chosen at build time from the compiler's target: AVX-512 (F, VL, CD: 8 doubles)
// or AVX2 + FMA (4 doubles); any other target (the portable build, SPHSTUDY_NATIVE=OFF) gets
// SPHCORE_SIMD = 0 and the scalar pair loops of fluid_passes.hpp, as does a build configured
// with -C cmake.define.SPHSTUDY_SIMD=OFF. An AVX2 build for callgrind (which does not run
// AVX-512): -C cmake.define.SPHSTUDY_NATIVE=OFF -C "cmake.define.CMAKE_CXX_FLAGS=-mavx2 -mfma".
#pragma once
#include <cstdint>
#include "types.hpp"

#if defined(SPHCORE_NO_SIMD)
#define SPHCORE_SIMD 0
#elif defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512CD__)
#define SPHCORE_SIMD 512
#elif defined(__AVX2__) && defined(__FMA__)
#define SPHCORE_SIMD 256
#else
#define SPHCORE_SIMD 0
#endif

// The vector force pass shares one divide between 1/r and 1/(r^2 + eta^2) (fluid_passes.hpp);
// -DSPHCORE_MERGED_DIVIDES=0 keeps the two divides of the scalar loop.
#ifndef SPHCORE_MERGED_DIVIDES
#define SPHCORE_MERGED_DIVIDES 1
#endif

#if SPHCORE_SIMD
#include <immintrin.h>

namespace sphcore::simd {

#if SPHCORE_SIMD == 512
constexpr int W = 8;
struct M {  // lane mask
  __mmask8 m;
};
struct D {  // W doubles
  __m512d v;
  D() = default;
  D(__m512d x) : v(x) {}
  D(Real x) : v(_mm512_set1_pd(x)) {}
};
struct I {  // W int32 (particle indices, kinds, phases)
  __m256i v;
};
inline D operator+(D a, D b) { return _mm512_add_pd(a.v, b.v); }
inline D operator-(D a, D b) { return _mm512_sub_pd(a.v, b.v); }
inline D operator*(D a, D b) { return _mm512_mul_pd(a.v, b.v); }
inline D operator/(D a, D b) { return _mm512_div_pd(a.v, b.v); }
inline D operator-(D a) { return _mm512_sub_pd(_mm512_setzero_pd(), a.v); }
inline D sqrt(D a) { return _mm512_maskz_sqrt_pd(0xff, a.v); }  // (maskz: see gather)
inline D max(D a, D b) { return _mm512_maskz_max_pd(0xff, a.v, b.v); }
inline M operator<(D a, D b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline M operator>(D a, D b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline M operator&(M a, M b) { return {static_cast<__mmask8>(a.m & b.m)}; }
inline M operator|(M a, M b) { return {static_cast<__mmask8>(a.m | b.m)}; }
inline M andnot(M a, M b) { return {static_cast<__mmask8>(~a.m & b.m)}; }  // !a & b
inline M none() { return {0}; }
inline bool any(M a) { return a.m != 0; }
inline bool lane(M a, int j) { return (a.m >> j) & 1; }
inline D select(M c, D a, D b) { return _mm512_mask_blend_pd(c.m, b.v, a.v); }  // c ? a : b
inline D zero_unless(M c, D a) { return _mm512_maskz_mov_pd(c.m, a.v); }
inline D add_if(M c, D s, D x) { return _mm512_mask_add_pd(s.v, c.m, s.v, x.v); }  // c ? s + x : s
inline void store(Real* p, D a) { _mm512_storeu_pd(p, a.v); }
inline M first(int m) { return {static_cast<__mmask8>((1u << m) - 1)}; }  // lanes [0, m), m <= W
inline D load_first(const Real* p, M c) { return _mm512_maskz_loadu_pd(c.m, p); }  // masked-off lanes: 0

inline I iload(const std::int32_t* p) { return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))}; }
inline I iset1(std::int32_t x) { return {_mm256_set1_epi32(x)}; }
inline I operator+(I a, I b) { return {_mm256_add_epi32(a.v, b.v)}; }
inline I operator*(I a, I b) { return {_mm256_mullo_epi32(a.v, b.v)}; }
inline M operator<(I a, I b) { return {_mm256_cmplt_epi32_mask(a.v, b.v)}; }
inline M operator==(I a, I b) { return {_mm256_cmpeq_epi32_mask(a.v, b.v)}; }
inline M operator!=(I a, I b) { return {_mm256_cmpneq_epi32_mask(a.v, b.v)}; }
inline void istore(std::int32_t* p, I a) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), a.v); }
inline I load_first(const std::int32_t* p, M c) { return {_mm256_maskz_loadu_epi32(c.m, p)}; }
// Writes the lanes of a where c holds to p[0..), in lane order (W entries of p are written);
// returns how many.
inline int compress_store(std::int32_t* p, I a, M c) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), _mm256_maskz_compress_epi32(c.m, a.v));
  return __builtin_popcount(c.m);
}
// base[idx] per lane.
// (The masked forms with a defined source: GCC 12's plain forms warn of an undefined one.)
inline D gather(const Real* base, I idx) { return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, idx.v, base, 8); }
inline I gather(const std::int32_t* base, I idx) { return {_mm256_i32gather_epi32(base, idx.v, 4)}; }
// c ? base[idx] : src per lane; masked-off lanes read nothing.
inline D gather_if(M c, D src, const Real* base, I idx) { return _mm512_mask_i32gather_pd(src.v, c.m, idx.v, base, 8); }
inline I gather_if(M c, I src, const std::int32_t* base, I idx) {
  return {_mm256_mmask_i32gather_epi32(src.v, c.m, idx.v, base, 4)};
}

// One 64-bit word per lane: the active-pair masks (ActivePairs).
struct Bits {
  __m512i v;
  static Bits zero() { return {_mm512_setzero_si512()}; }
  static Bits gather(const std::uint64_t* base, I idx) {
    return {_mm512_mask_i32gather_epi64(_mm512_setzero_si512(), 0xff, idx.v, reinterpret_cast<const long long*>(base), 8)};
  }
  // Sets bit k of the lanes where c holds.
  void set_bit_if(M c, int k) { v = _mm512_mask_or_epi64(v, c.m, v, _mm512_set1_epi64(std::int64_t(1) << k)); }
  void store(std::uint64_t* p) const { _mm512_storeu_si512(p, v); }
  // The lanes with a bit left: their lowest set bit's position in `pos`, which is then cleared.
  M pop_lowest(I& pos) {
    const __mmask8 live = _mm512_test_epi64_mask(v, v);
    const __m512i low = _mm512_and_si512(v, _mm512_sub_epi64(_mm512_setzero_si512(), v));
    pos.v = _mm512_maskz_cvtepi64_epi32(0xff, _mm512_sub_epi64(_mm512_set1_epi64(63), _mm512_lzcnt_epi64(low)));
    v = _mm512_and_si512(v, _mm512_sub_epi64(v, _mm512_set1_epi64(1)));
    return {live};
  }
};

#else  // AVX2 + FMA
constexpr int W = 4;
struct M {  // lane mask: all ones or all zeros per 64-bit lane
  __m256d m;
};
struct D {
  __m256d v;
  D() = default;
  D(__m256d x) : v(x) {}
  D(Real x) : v(_mm256_set1_pd(x)) {}
};
struct I {
  __m128i v;
};
inline D operator+(D a, D b) { return _mm256_add_pd(a.v, b.v); }
inline D operator-(D a, D b) { return _mm256_sub_pd(a.v, b.v); }
inline D operator*(D a, D b) { return _mm256_mul_pd(a.v, b.v); }
inline D operator/(D a, D b) { return _mm256_div_pd(a.v, b.v); }
inline D operator-(D a) { return _mm256_sub_pd(_mm256_setzero_pd(), a.v); }
inline D sqrt(D a) { return _mm256_sqrt_pd(a.v); }
inline D max(D a, D b) { return _mm256_max_pd(a.v, b.v); }
inline M operator<(D a, D b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
inline M operator>(D a, D b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline M operator&(M a, M b) { return {_mm256_and_pd(a.m, b.m)}; }
inline M operator|(M a, M b) { return {_mm256_or_pd(a.m, b.m)}; }
inline M andnot(M a, M b) { return {_mm256_andnot_pd(a.m, b.m)}; }
inline M none() { return {_mm256_setzero_pd()}; }
inline bool any(M a) { return _mm256_movemask_pd(a.m) != 0; }
inline bool lane(M a, int j) { return (_mm256_movemask_pd(a.m) >> j) & 1; }
inline D select(M c, D a, D b) { return _mm256_blendv_pd(b.v, a.v, c.m); }
inline D zero_unless(M c, D a) { return _mm256_and_pd(c.m, a.v); }
inline D add_if(M c, D s, D x) { return _mm256_add_pd(s.v, _mm256_and_pd(c.m, x.v)); }
inline void store(Real* p, D a) { _mm256_storeu_pd(p, a.v); }
inline M first(int m) {
  return {_mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(m), _mm256_setr_epi64x(0, 1, 2, 3)))};
}
inline D load_first(const Real* p, M c) { return _mm256_maskload_pd(p, _mm256_castpd_si256(c.m)); }

inline M from_i32(__m128i c) { return {_mm256_castsi256_pd(_mm256_cvtepi32_epi64(c))}; }
inline __m128i to_i32(M c) {
  const __m256i packed = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(c.m), _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
  return _mm256_castsi256_si128(packed);
}
inline I iload(const std::int32_t* p) { return {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))}; }
inline I iset1(std::int32_t x) { return {_mm_set1_epi32(x)}; }
inline I operator+(I a, I b) { return {_mm_add_epi32(a.v, b.v)}; }
inline I operator*(I a, I b) { return {_mm_mullo_epi32(a.v, b.v)}; }
inline M operator<(I a, I b) { return from_i32(_mm_cmplt_epi32(a.v, b.v)); }
inline M operator==(I a, I b) { return from_i32(_mm_cmpeq_epi32(a.v, b.v)); }
inline M operator!=(I a, I b) { return from_i32(_mm_xor_si128(_mm_cmpeq_epi32(a.v, b.v), _mm_set1_epi32(-1))); }
inline void istore(std::int32_t* p, I a) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), a.v); }
inline I load_first(const std::int32_t* p, M c) { return {_mm_maskload_epi32(p, to_i32(c))}; }
inline int compress_store(std::int32_t* p, I a, M c) {
  alignas(16) std::int32_t t[4];
  istore(t, a);
  int n = 0;
  for (int bits = _mm256_movemask_pd(c.m); bits; bits &= bits - 1) p[n++] = t[__builtin_ctz(bits)];
  return n;
}
// (The masked forms with a defined source: GCC 12's plain forms warn of an undefined one.)
inline D gather(const Real* base, I idx) {
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, idx.v, all, 8);
}
inline I gather(const std::int32_t* base, I idx) {
  return {_mm_mask_i32gather_epi32(_mm_setzero_si128(), base, idx.v, _mm_set1_epi32(-1), 4)};
}
inline D gather_if(M c, D src, const Real* base, I idx) { return _mm256_mask_i32gather_pd(src.v, base, idx.v, c.m, 8); }
inline I gather_if(M c, I src, const std::int32_t* base, I idx) {
  return {_mm_mask_i32gather_epi32(src.v, base, idx.v, to_i32(c), 4)};
}

struct Bits {
  __m256i v;
  static Bits zero() { return {_mm256_setzero_si256()}; }
  static Bits gather(const std::uint64_t* base, I idx) {
    return {_mm256_mask_i32gather_epi64(_mm256_setzero_si256(), reinterpret_cast<const long long*>(base), idx.v,
                                        _mm256_set1_epi64x(-1), 8)};
  }
  void set_bit_if(M c, int k) {
    v = _mm256_or_si256(v, _mm256_and_si256(_mm256_castpd_si256(c.m), _mm256_set1_epi64x(std::int64_t(1) << k)));
  }
  void store(std::uint64_t* p) const { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  // AVX2 has no vector count of leading zeros: the four lanes' positions are found one by one.
  M pop_lowest(I& pos) {
    alignas(32) std::uint64_t w[4];
    alignas(32) std::int64_t live[4];
    alignas(16) std::int32_t p[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(w), v);
    for (int j = 0; j < 4; ++j) {
      p[j] = w[j] ? __builtin_ctzll(w[j]) : 0;
      live[j] = w[j] ? -1 : 0;
      w[j] &= w[j] - 1;
    }
    v = _mm256_load_si256(reinterpret_cast<const __m256i*>(w));
    pos.v = _mm_load_si128(reinterpret_cast<const __m128i*>(p));
    return {_mm256_castsi256_pd(_mm256_load_si256(reinterpret_cast<const __m256i*>(live)))};
  }
};
#endif

inline D& operator+=(D& a, D b) { return a = a + b; }
inline D& operator-=(D& a, D b) { return a = a - b; }

// The helpers of select.hpp, for lanes (the same operations; the compiler may fuse a product
// into a sum differently from the scalar loop, so a lane can differ from it in the last bit).
inline D relu_sub(D c, D x) { return max(c - x, D(0.0)); }
inline D select_gt(D a, D b, D v) { return zero_unless(a > b, v); }
inline D dot2(D a, D b, D c, D d) { return c * d + a * b; }

}  // namespace sphcore::simd
#endif
