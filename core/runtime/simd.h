// The one place Kinevo's runtime names SIMD intrinsics: four floats at a
// time, SSE2 (the x86-64 baseline, so no -march flag) with a scalar fallback
// that computes the same lanes on other targets. Only core/runtime/ includes
// this header (tests/tools/include_rules.sh: nothing else includes
// intrinsics), so a port to NEON or AVX touches this file alone.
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

}  // namespace kinevo::core::simd
