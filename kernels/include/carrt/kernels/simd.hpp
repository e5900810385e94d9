#pragma once
// The one place that knows the instruction set: batch types and the handful of
// operations the kernels use, overloaded for plain double so every kernel can be
// written once, generic over T = double (the scalar reference) or T = Batch.
#include <cmath>
#include <cstdint>
#include <xsimd/xsimd.hpp>

namespace carrt::kernels::simd {

using Batch = xsimd::batch<double>;
using Mask = Batch::batch_bool_type;
using Index = xsimd::batch<std::int64_t>;
inline constexpr std::size_t kLanes = Batch::size;
/// Whether lanes pay off for gather-bound kernels (bilinear lookups): AVX2 and
/// wider have hardware gathers; the x86-64 baseline (SSE2, 2 lanes) emulates
/// gathers and 64-bit index arithmetic, which measured slower than scalar code
/// (docs/performance.md), so such kernels fall back to their scalar form there.
inline constexpr bool kGathersPay = kLanes >= 4;

// ---- scalar overloads ----
inline double select(bool m, double a, double b) { return m ? a : b; }
inline double vmin(double a, double b) { return a < b ? a : b; }
inline double vmax(double a, double b) { return a > b ? a : b; }
inline double vfloor(double a) { return std::floor(a); }
inline double vsqrt(double a) { return std::sqrt(a); }
inline std::int64_t to_index(double a) { return static_cast<std::int64_t>(a); }
inline double gather(const double* p, std::int64_t i) { return p[i]; }
inline bool any(bool m) { return m; }
inline void sincos(double a, double& s, double& c) {
  s = std::sin(a);
  c = std::cos(a);
}

// ---- batch overloads ----
inline Batch select(const Mask& m, const Batch& a, const Batch& b) { return xsimd::select(m, a, b); }
inline Batch vmin(const Batch& a, const Batch& b) { return xsimd::min(a, b); }
inline Batch vmax(const Batch& a, const Batch& b) { return xsimd::max(a, b); }
inline Batch vfloor(const Batch& a) { return xsimd::floor(a); }
inline Batch vsqrt(const Batch& a) { return xsimd::sqrt(a); }
inline Index to_index(const Batch& a) { return xsimd::to_int(a); }
/// Hardware gathers where the batch is AVX-512 or AVX2 wide: xsimd 8.1's
/// Batch::gather names its kernel with explicit template arguments that the
/// AVX-512F/AVX2 overloads cannot take, so it always picks the generic path
/// (eight scalar loads and lane inserts), which perf measured at 35 % of a
/// one-thread CARRT*(W) solve on AVX-512. Same values, loaded by one instruction (the masked
/// form, all lanes on: GCC 12 warns that the plain one reads an undefined source).
inline Batch gather(const double* p, const Index& i) {
#if XSIMD_WITH_AVX512F
  if constexpr (kLanes == 8) return Batch(_mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xFF, i, p, sizeof(double)));
#elif XSIMD_WITH_AVX2
  if constexpr (kLanes == 4) return Batch(_mm256_mask_i64gather_pd(_mm256_setzero_pd(), p, i, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), sizeof(double)));
#endif
  return Batch::gather(p, i);
}
inline bool any(const Mask& m) { return xsimd::any(m); }
inline void sincos(const Batch& a, Batch& s, Batch& c) {
  const auto sc = xsimd::sincos(a);
  s = sc.first;
  c = sc.second;
}

inline Batch load(const double* p) { return Batch::load_unaligned(p); }
inline void store(const Batch& b, double* p) { b.store_unaligned(p); }

}  // namespace carrt::kernels::simd
