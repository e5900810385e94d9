#pragma once
// The one place that knows the instruction set: batch types and the handful of
// operations the kernels use, overloaded for plain double so every kernel can be
// written once, generic over T = double (the scalar reference) or T = Batch.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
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

/// One step of a spin-wait: tells the core (and a hyperthread sibling) the loop
/// only polls memory.
inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// ---- scalar overloads ----
inline double select(bool m, double a, double b) { return m ? a : b; }
inline double vmin(double a, double b) { return a < b ? a : b; }
inline double vmax(double a, double b) { return a > b ? a : b; }
inline double vfloor(double a) { return std::floor(a); }
inline double vsqrt(double a) { return std::sqrt(a); }
inline std::int64_t to_index(double a) { return static_cast<std::int64_t>(a); }
inline double gather(const double* p, std::int64_t i) { return p[i]; }
/// A word of two single-precision values (low half first), as PairGrid2 stores them.
inline void gather_pair(const std::uint64_t* p, std::int64_t i, double& lo, double& hi) {
  const std::uint64_t w = p[i];
  const auto lo_bits = static_cast<std::uint32_t>(w), hi_bits = static_cast<std::uint32_t>(w >> 32);
  float a, b;
  std::memcpy(&a, &lo_bits, sizeof a);
  std::memcpy(&b, &hi_bits, sizeof b);
  lo = a;
  hi = b;
}
inline bool any(bool m) { return m; }
inline void sincos(double a, double& s, double& c) {
  s = std::sin(a);
  c = std::cos(a);
}

// ---- batch overloads ----
inline Batch select(const Mask& m, const Batch& a, const Batch& b) {
  return xsimd::select(m, a, b);
}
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
  if constexpr (kLanes == 8)
    return Batch(_mm512_mask_i64gather_pd(_mm512_setzero_pd(), 0xFF, i, p, sizeof(double)));
#elif XSIMD_WITH_AVX2
  if constexpr (kLanes == 4)
    return Batch(_mm256_mask_i64gather_pd(
        _mm256_setzero_pd(), p, i, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), sizeof(double)));
#endif
  return Batch::gather(p, i);
}
/// gather_pair for a batch of indices: one 64-bit gather, then the low and the
/// high halves widened to double.
inline void gather_pair(const std::uint64_t* p, const Index& i, Batch& lo, Batch& hi) {
#if XSIMD_WITH_AVX512F
  if constexpr (kLanes == 8) {
    const __m512i w =
        _mm512_mask_i64gather_epi64(_mm512_setzero_si512(), 0xFF, i, p, sizeof(std::uint64_t));
    lo = Batch(_mm512_cvtps_pd(_mm256_castsi256_ps(_mm512_cvtepi64_epi32(w))));
    hi = Batch(
        _mm512_cvtps_pd(_mm256_castsi256_ps(_mm512_cvtepi64_epi32(_mm512_srli_epi64(w, 32)))));
    return;
  }
#elif XSIMD_WITH_AVX2
  if constexpr (kLanes == 4) {
    const __m256i w =
        _mm256_mask_i64gather_epi64(_mm256_setzero_si256(), reinterpret_cast<const long long*>(p),
                                    i, _mm256_set1_epi64x(-1), sizeof(std::uint64_t));
    const __m256i split = _mm256_permutevar8x32_epi32(w, _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7));
    lo = Batch(_mm256_cvtps_pd(_mm_castsi128_ps(_mm256_castsi256_si128(split))));
    hi = Batch(_mm256_cvtps_pd(_mm_castsi128_ps(_mm256_extracti128_si256(split, 1))));
    return;
  }
#endif
  alignas(64) std::array<std::int64_t, kLanes> at{};
  alignas(64) std::array<double, kLanes> l{}, h{};
  i.store_aligned(at.data());
  for (std::size_t k = 0; k < kLanes; ++k) gather_pair(p, at[k], l[k], h[k]);
  lo = Batch::load_aligned(l.data());
  hi = Batch::load_aligned(h.data());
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
