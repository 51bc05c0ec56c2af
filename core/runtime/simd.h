// The one place Kinevo's runtime names SIMD intrinsics: four floats at a
// time, SSE2 (the x86-64 baseline, so no -march flag) with a scalar fallback
// that computes the same lanes on other targets. core/runtime/ and the
// GA's hottest fitness loop (evolve/fitness/terms.cpp) include this header;
// nothing else includes intrinsics (tests/tools/include_rules.sh), so a port
// to NEON or AVX touches this file alone.
//
// Every operation is lane-wise and IEEE single precision (no fast
// reciprocal estimates): results equal the scalar code's to the rounding of
// each operation, which the runtime's 1e-5 equivalence tests rely on.
#pragma once

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define KINEVO_SIMD_SSE2 1
#else
#include <cmath>
#endif

namespace kinevo::core::simd {

#if KINEVO_SIMD_SSE2

struct F4 {
  __m128 v;
};

inline F4 Splat(float s) {
  return {_mm_set1_ps(s)};
}
inline F4 Zero() {
  return {_mm_setzero_ps()};
}
// Unaligned load / store of 4 consecutive floats.
inline F4 Load(const float* p) {
  return {_mm_loadu_ps(p)};
}
inline void Store(float* p, F4 a) {
  _mm_storeu_ps(p, a.v);
}
inline F4 operator+(F4 a, F4 b) {
  return {_mm_add_ps(a.v, b.v)};
}
inline F4 operator-(F4 a, F4 b) {
  return {_mm_sub_ps(a.v, b.v)};
}
inline F4 operator*(F4 a, F4 b) {
  return {_mm_mul_ps(a.v, b.v)};
}
inline F4 operator/(F4 a, F4 b) {
  return {_mm_div_ps(a.v, b.v)};
}
inline F4 Sqrt(F4 a) {
  return {_mm_sqrt_ps(a.v)};
}
// Lane i of the result is lane `lane` of a, for all four lanes.
template <int lane>
inline F4 Broadcast(F4 a) {
  return {_mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(lane, lane, lane, lane))};
}
// Rows become columns: afterwards a holds the old lanes 0 of a, b, c, d.
inline void Transpose(F4& a, F4& b, F4& c, F4& d) {
  _MM_TRANSPOSE4_PS(a.v, b.v, c.v, d.v);
}
// Nearest integer (ties to even), for |a| < 2^31.
inline F4 Round(F4 a) {
  return {_mm_cvtepi32_ps(_mm_cvtps_epi32(a.v))};
}
// Lane-wise comparisons as masks; Select takes b where the mask is set, else a.
inline F4 Equal(F4 a, F4 b) {
  return {_mm_cmpeq_ps(a.v, b.v)};
}
inline F4 Less(F4 a, F4 b) {
  return {_mm_cmplt_ps(a.v, b.v)};
}
inline F4 Select(F4 mask, F4 a, F4 b) {
  return {_mm_or_ps(_mm_and_ps(mask.v, b.v), _mm_andnot_ps(mask.v, a.v))};
}
// Bit i set when lane i of the mask is set.
inline int MoveMask(F4 mask) {
  return _mm_movemask_ps(mask.v);
}
// a < b ? a : b and a > b ? a : b, lane-wise (std::min / std::max for
// ordered values).
inline F4 Min(F4 a, F4 b) {
  return {_mm_min_ps(a.v, b.v)};
}
inline F4 Max(F4 a, F4 b) {
  return {_mm_max_ps(a.v, b.v)};
}
inline F4 Abs(F4 a) {
  return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)};
}

#else

struct F4 {
  float v[4];
};

inline F4 Splat(float s) {
  return {{s, s, s, s}};
}
inline F4 Zero() {
  return Splat(0.0f);
}
inline F4 Load(const float* p) {
  return {{p[0], p[1], p[2], p[3]}};
}
inline void Store(float* p, F4 a) {
  for (int i = 0; i < 4; ++i) p[i] = a.v[i];
}
#define KINEVO_SIMD_LANEWISE(op)                           \
  inline F4 operator op(F4 a, F4 b) {                      \
    F4 r;                                                  \
    for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] op b.v[i]; \
    return r;                                              \
  }
KINEVO_SIMD_LANEWISE(+)
KINEVO_SIMD_LANEWISE(-)
KINEVO_SIMD_LANEWISE(*)
KINEVO_SIMD_LANEWISE(/)
#undef KINEVO_SIMD_LANEWISE
inline F4 Sqrt(F4 a) {
  for (float& x : a.v) x = std::sqrt(x);
  return a;
}
template <int lane>
inline F4 Broadcast(F4 a) {
  return Splat(a.v[lane]);
}
inline F4 Round(F4 a) {
  for (float& x : a.v) x = std::nearbyint(x);
  return a;
}
// Masks are all-ones (as the SSE2 compare gives: a NaN pattern) or zero.
inline F4 Equal(F4 a, F4 b) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] == b.v[i] ? std::nanf("") : 0.0f;
  return r;
}
inline F4 Less(F4 a, F4 b) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] < b.v[i] ? std::nanf("") : 0.0f;
  return r;
}
inline F4 Select(F4 mask, F4 a, F4 b) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = mask.v[i] != 0.0f || std::isnan(mask.v[i]) ? b.v[i] : a.v[i];
  return r;
}
inline int MoveMask(F4 mask) {
  int bits = 0;
  for (int i = 0; i < 4; ++i) {
    if (mask.v[i] != 0.0f || std::isnan(mask.v[i])) bits |= 1 << i;
  }
  return bits;
}
inline F4 Min(F4 a, F4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline F4 Max(F4 a, F4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline F4 Abs(F4 a) {
  for (float& x : a.v) x = std::fabs(x);
  return a;
}
inline void Transpose(F4& a, F4& b, F4& c, F4& d) {
  F4 r[4] = {a, b, c, d};
  F4 t[4];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) t[i].v[j] = r[j].v[i];
  }
  a = t[0];
  b = t[1];
  c = t[2];
  d = t[3];
}

#endif

// sin and cos of four angles (radians, |a| < 1e5), within 2 ulp of sincosf
// on [-pi, pi] (tests/core/runtime/simd_test.cpp). Cody-Waite reduction to
// r = a - k pi/2 in [-pi/4, pi/4], Cephes' minimax polynomials for sin r
// and cos r, then the quadrant k mod 4 swaps and negates them.
inline void SinCos(F4 a, F4* sin_out, F4* cos_out) {
  const F4 k = Round(a * Splat(0.63661977236758134f));  // 2 / pi
  // pi/2 in three parts whose products with k are exact for |k| < 2^16.
  F4 r = a - k * Splat(1.5703125f);
  r = r - k * Splat(4.837512969970703125e-4f);
  r = r - k * Splat(7.54978995489188216e-8f);
  const F4 z = r * r;
  const F4 s = r + r * z *
                       (Splat(-1.6666654611e-1f) +
                        z * (Splat(8.3321608736e-3f) + z * Splat(-1.9515295891e-4f)));
  const F4 c = Splat(1.0f) - Splat(0.5f) * z +
               z * z *
                   (Splat(4.166664568298827e-2f) +
                    z * (Splat(-1.388731625493765e-3f) + z * Splat(2.443315711809948e-5f)));
  // q = k mod 4 in {0, 1, 2, 3}.
  const F4 q = k - Splat(4.0f) * Round((k - Splat(1.5f)) * Splat(0.25f));
  const F4 odd = Equal(q, Splat(1.0f));
  const F4 odd3 = Equal(q, Splat(3.0f));
  const F4 swap = Select(odd, odd3, odd);  // q == 1 or q == 3
  const F4 sin_r = Select(swap, s, c);
  const F4 cos_r = Select(swap, c, s);
  // sin is negative for q = 2, 3; cos for q = 1, 2.
  const F4 zero = Zero();
  const F4 sin_neg = Less(Splat(1.5f), q);
  const F4 cos_neg = Select(Equal(q, Splat(2.0f)), odd, Equal(q, Splat(2.0f)));
  *sin_out = Select(sin_neg, sin_r, zero - sin_r);
  *cos_out = Select(cos_neg, cos_r, zero - cos_r);
}

}  // namespace kinevo::core::simd
