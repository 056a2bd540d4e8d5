#pragma once
// Lane vectors of doubles for neighbour loops (the GCC/Clang vector extension): four lanes (one
// AVX instruction or two SSE2 ones per operation) and eight (one AVX-512 instruction, two AVX
// or four SSE2 ones). A loop over a neighbour row puts neighbour k in lane k mod the width and
// adds the lanes in a fixed order at the end, so its result is defined by the source alone: the
// same bits with or without AVX, on any number of threads. Every operation here is correctly
// rounded IEEE arithmetic (no reassociation, no approximations).
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace rb::simd {

using D4 = double __attribute__((vector_size(32)));
using I4 = std::int64_t __attribute__((vector_size(32)));  ///< lane masks (-1 true, 0 false)

inline D4 splat(double v) {
  return D4{v, v, v, v};
}

/// Consecutive doubles from memory as a lane vector (no alignment required).
template <class V = D4>
inline V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
inline void store(double* p, V v) {
  std::memcpy(p, &v, sizeof v);
}

inline D4 sqrt(D4 v) {
#if defined(__AVX__)
  return _mm256_sqrt_pd(v);
#else
  return D4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

/// (l0 + l1) + (l2 + l3).
inline double sum(D4 v) {
  return (v[0] + v[1]) + (v[2] + v[3]);
}
inline double hmax(D4 v) {
  const double a = v[0] > v[1] ? v[0] : v[1], b = v[2] > v[3] ? v[2] : v[3];
  return a > b ? a : b;
}

using U4 = std::uint32_t __attribute__((vector_size(16)));
using U8 = std::uint32_t __attribute__((vector_size(32)));

/// Lane l of the result is v[idx[l]]: a shuffle by indices known only at run time (GCC's
/// two-operand __builtin_shuffle; Clang has no such builtin, so the same instruction by name).
inline U4 permute(U4 v, U4 idx) {
#if !defined(__clang__)
  return __builtin_shuffle(v, idx);
#elif defined(__AVX__)
  return reinterpret_cast<U4>(
      _mm_permutevar_ps(reinterpret_cast<__m128>(v), reinterpret_cast<__m128i>(idx)));
#else
  return U4{v[idx[0]], v[idx[1]], v[idx[2]], v[idx[3]]};
#endif
}
inline U8 permute(U8 v, U8 idx) {
#if !defined(__clang__)
  return __builtin_shuffle(v, idx);
#elif defined(__AVX2__)
  return reinterpret_cast<U8>(
      _mm256_permutevar8x32_epi32(reinterpret_cast<__m256i>(v), reinterpret_cast<__m256i>(idx)));
#else
  U8 r;
  for (int l = 0; l < 8; ++l) r[l] = v[idx[l]];
  return r;
#endif
}

/// Lane bits of a mask (bit l set if lane l is true).
inline unsigned bits(I4 mask) {
#if defined(__AVX__)
  return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(mask)));
#else
  return static_cast<unsigned>((mask[0] & 1) | (mask[1] & 2) | (mask[2] & 4) | (mask[3] & 8));
#endif
}

/// Stores the idx[l] of the lanes set in mask to out[0..), in lane order, and returns how many
/// (out must have room for four). A table shuffle, so there is no chain of dependent stores.
inline unsigned compress(I4 mask, const std::uint32_t* idx, std::uint32_t* out) {
  static constexpr U4 kPick[16] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0},
                                   {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
                                   {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
                                   {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
  const unsigned b = bits(mask);
  U4 v;
  std::memcpy(&v, idx, sizeof v);
  const U4 picked = permute(v, kPick[b]);
  std::memcpy(out, &picked, sizeof picked);
  return static_cast<unsigned>(__builtin_popcount(b));
}

/// Transposes four rows of four (r_l = four consecutive fields of item l) into four columns
/// (c_f = field f of items 0..3).
inline void transpose(D4 r0, D4 r1, D4 r2, D4 r3, D4& c0, D4& c1, D4& c2, D4& c3) {
  const D4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6);
  const D4 t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
  const D4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6);
  const D4 t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  c0 = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  c1 = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  c2 = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  c3 = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

/// Fields [first, first + 4) of the packed records base[idx[0..3]] as four lane vectors.
template <class Pack>
inline void gather4(const Pack* base, const std::uint32_t* idx, std::size_t first, D4& c0, D4& c1,
                    D4& c2, D4& c3) {
  auto row = [&](int l) { return load(reinterpret_cast<const double*>(base + idx[l]) + first); };
  transpose(row(0), row(1), row(2), row(3), c0, c1, c2, c3);
}

// Eight-lane double vectors: the same contract as D4 (neighbour k in lane k mod 8, lanes added
// in a fixed order), one AVX-512 instruction, two AVX ones or four SSE2 ones per operation.
using D8 = double __attribute__((vector_size(64)));
using I8 = std::int64_t __attribute__((vector_size(64)));

inline D8 sqrt(D8 v) {
#if defined(__AVX512F__) && defined(__clang__)
  return _mm512_sqrt_pd(v);
#elif defined(__AVX512F__)
  // (GCC's _mm512_sqrt_pd passes an undefined source to this builtin and warns about it.)
  return __builtin_ia32_sqrtpd512_mask(v, D8{}, static_cast<__mmask8>(-1),
                                       _MM_FROUND_CUR_DIRECTION);
#elif defined(__AVX__)
  const D4 lo = _mm256_sqrt_pd(D4{v[0], v[1], v[2], v[3]});
  const D4 hi = _mm256_sqrt_pd(D4{v[4], v[5], v[6], v[7]});
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#else
  D8 r;
  for (int l = 0; l < 8; ++l) r[l] = std::sqrt(v[l]);
  return r;
#endif
}

/// Per-lane select, max, min and max(t, 0), for either width.
template <class V, class M>
requires(std::same_as<V, D4> || std::same_as<V, D8>) inline V select(M mask, V a, V b) {
  return mask ? a : b;
}
template <class V>
requires(std::same_as<V, D4> || std::same_as<V, D8>) inline V max(V a, V b) {
  return a > b ? a : b;
}
template <class V>
requires(std::same_as<V, D4> || std::same_as<V, D8>) inline V min(V a, V b) {
  return a < b ? a : b;
}
template <class V>
requires(std::same_as<V, D4> || std::same_as<V, D8>) inline V pos(V t) {
  return t > 0.0 ? t : V{};
}

/// ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7)).
inline double sum(D8 v) {
  return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
}
inline double hmax(D8 v) {
  return hmax(D4{v[0] > v[4] ? v[0] : v[4], v[1] > v[5] ? v[1] : v[5], v[2] > v[6] ? v[2] : v[6],
                 v[3] > v[7] ? v[3] : v[7]});
}

inline unsigned bits(I8 mask) {
#if defined(__AVX512F__)
  return static_cast<unsigned>(
      _mm512_test_epi64_mask(reinterpret_cast<__m512i>(mask), reinterpret_cast<__m512i>(mask)));
#else
  unsigned b = 0;
  for (int l = 0; l < 8; ++l) b |= static_cast<unsigned>(mask[l] & 1) << l;
  return b;
#endif
}

/// As compress(I4, ...) for eight lanes (out must have room for eight).
inline unsigned compress(I8 mask, const std::uint32_t* idx, std::uint32_t* out) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
  const unsigned b = bits(mask);
  const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out),
                      _mm256_maskz_compress_epi32(static_cast<__mmask8>(b), v));
  return static_cast<unsigned>(__builtin_popcount(b));
#else
  const unsigned lo = compress(I4{mask[0], mask[1], mask[2], mask[3]}, idx, out);
  return lo + compress(I4{mask[4], mask[5], mask[6], mask[7]}, idx + 4, out + lo);
#endif
}

/// Fields [first, first + 4) of base[idx[0..7]] as four eight-lane vectors.
template <class Pack>
inline void gather8(const Pack* base, const std::uint32_t* idx, std::size_t first, D8& c0, D8& c1,
                    D8& c2, D8& c3) {
  D4 l0, l1, l2, l3, h0, h1, h2, h3;
  gather4(base, idx, first, l0, l1, l2, l3);
  gather4(base, idx + 4, first, h0, h1, h2, h3);
  c0 = __builtin_shufflevector(l0, h0, 0, 1, 2, 3, 4, 5, 6, 7);
  c1 = __builtin_shufflevector(l1, h1, 0, 1, 2, 3, 4, 5, 6, 7);
  c2 = __builtin_shufflevector(l2, h2, 0, 1, 2, 3, 4, 5, 6, 7);
  c3 = __builtin_shufflevector(l3, h3, 0, 1, 2, 3, 4, 5, 6, 7);
}

/// Lane f of the result is sum(v[f]), bit for bit (the same pairing tree), for eight
/// accumulators at once: seven vector additions instead of eight horizontal sums.
inline D8 sum8(const D8 (&v)[8]) {
  auto pairs = [](D8 a, D8 b) {
    return __builtin_shufflevector(a, b, 0, 8, 2, 10, 4, 12, 6, 14) +
           __builtin_shufflevector(a, b, 1, 9, 3, 11, 5, 13, 7, 15);
  };
  auto quads = [](D8 p, D8 q) {
    return __builtin_shufflevector(p, q, 0, 1, 8, 9, 4, 5, 12, 13) +
           __builtin_shufflevector(p, q, 2, 3, 10, 11, 6, 7, 14, 15);
  };
  const D8 s = quads(pairs(v[0], v[1]), pairs(v[2], v[3]));
  const D8 t = quads(pairs(v[4], v[5]), pairs(v[6], v[7]));
  return __builtin_shufflevector(s, t, 0, 1, 2, 3, 8, 9, 10, 11) +
         __builtin_shufflevector(s, t, 4, 5, 6, 7, 12, 13, 14, 15);
}

/// Stores the v[l] of the lanes set in mask to out[0..), in lane order, and returns how many
/// (out must have room for four).
inline unsigned compress(I4 mask, D4 v, double* out) {
  // A shuffle of the eight 32-bit halves (one vpermd with AVX2; a variable double shuffle has
  // no AVX2 instruction and would be done lane by lane).
  static constexpr U8 kPick[16] = {
      {0, 1, 0, 1, 0, 1, 0, 1}, {0, 1, 0, 1, 0, 1, 0, 1}, {2, 3, 0, 1, 0, 1, 0, 1},
      {0, 1, 2, 3, 0, 1, 0, 1}, {4, 5, 0, 1, 0, 1, 0, 1}, {0, 1, 4, 5, 0, 1, 0, 1},
      {2, 3, 4, 5, 0, 1, 0, 1}, {0, 1, 2, 3, 4, 5, 0, 1}, {6, 7, 0, 1, 0, 1, 0, 1},
      {0, 1, 6, 7, 0, 1, 0, 1}, {2, 3, 6, 7, 0, 1, 0, 1}, {0, 1, 2, 3, 6, 7, 0, 1},
      {4, 5, 6, 7, 0, 1, 0, 1}, {0, 1, 4, 5, 6, 7, 0, 1}, {2, 3, 4, 5, 6, 7, 0, 1},
      {0, 1, 2, 3, 4, 5, 6, 7}};
  const unsigned b = bits(mask);
  const U8 picked = permute(reinterpret_cast<U8>(v), kPick[b]);
  std::memcpy(out, &picked, sizeof picked);
  return static_cast<unsigned>(__builtin_popcount(b));
}

/// As above for eight lanes (out must have room for eight).
inline unsigned compress(I8 mask, D8 v, double* out) {
#if defined(__AVX512F__)
  const unsigned b = bits(mask);
  _mm512_storeu_pd(out, _mm512_maskz_compress_pd(static_cast<__mmask8>(b), v));
  return static_cast<unsigned>(__builtin_popcount(b));
#else
  const unsigned lo =
      compress(I4{mask[0], mask[1], mask[2], mask[3]}, D4{v[0], v[1], v[2], v[3]}, out);
  return lo +
         compress(I4{mask[4], mask[5], mask[6], mask[7]}, D4{v[4], v[5], v[6], v[7]}, out + lo);
#endif
}

/// Fields [first, first + 8) of base[idx[0..7]] as eight eight-lane vectors (c[f] lane l =
/// field first + f of item l): one load per item and a three-stage shuffle transpose.
template <class Pack>
inline void gather8x8(const Pack* base, const std::uint32_t* idx, std::size_t first, D8 (&c)[8]) {
  D8 r[8];
  for (int l = 0; l < 8; ++l)
    r[l] = load<D8>(reinterpret_cast<const double*>(base + idx[l]) + first);
  D8 a[8];
  for (int k = 0; k < 4; ++k) {
    a[k] = __builtin_shufflevector(r[2 * k], r[2 * k + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    a[k + 4] = __builtin_shufflevector(r[2 * k], r[2 * k + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  // a[k] holds the even fields of rows 2k, 2k+1; a[k + 4] the odd ones.
  D8 b[8];
  for (int half = 0; half < 2; ++half)
    for (int par = 0; par < 2; ++par) {
      const D8 p = a[par * 4 + half * 2], q = a[par * 4 + half * 2 + 1];
      // fields par + {0, 4} and par + {2, 6} of rows 4 half .. 4 half + 3
      b[half * 4 + par] = __builtin_shufflevector(p, q, 0, 1, 8, 9, 4, 5, 12, 13);
      b[half * 4 + par + 2] = __builtin_shufflevector(p, q, 2, 3, 10, 11, 6, 7, 14, 15);
    }
  // b[half * 4 + j] holds fields j and j + 4 (j = 0..3) of rows 4 half .. 4 half + 3.
  for (int j = 0; j < 4; ++j) {
    c[j] = __builtin_shufflevector(b[j], b[4 + j], 0, 1, 2, 3, 8, 9, 10, 11);
    c[j + 4] = __builtin_shufflevector(b[j], b[4 + j], 4, 5, 6, 7, 12, 13, 14, 15);
  }
}

}  // namespace rb::simd
