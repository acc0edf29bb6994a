// md/fast_log.hpp -- a natural logarithm in plain double arithmetic, for vectorised loops.
//
// std::log is a library call: a loop calling it does not vectorise (GCC maps it to a vector
// library only under -ffast-math, whose results would differ between machines). fast_log is
// written with IEEE additions, multiplications, one division and integer operations on the bit
// pattern only, so the compiler can vectorise a loop over it, and every vector width (the AVX2
// and the default clone of the force pass) gives the same bits as the scalar code, provided no
// FMA contraction (the engine is built without FMA: the "avx2" clone target does not enable it).
//
// Method: x = 2^e m with m in [sqrt(1/2), sqrt(2)) from the exponent and mantissa bits;
// f = m - 1 (exact); s = f / (2 + f), so that log(1 + f) = 2 atanh(s) = 2 s + s R(s^2) with
// R(z) = sum_k 2 z^k / (2k + 1) (Taylor series of atanh, |s| <= 0.172, z <= 0.0295: nine terms
// leave a relative truncation error below 3e-17; Estrin's scheme); written as f - (f^2/2 - s (f^2/2 + R)) so that
// the leading term f is exact; e ln 2 is added as e ln2_hi (exact: ln2_hi has 20 significant
// bits) plus e ln2_lo. Accuracy: within 1 ulp of the correctly rounded logarithm (tested against
// std::log in tests/md).
//
// Domain: x positive, normal (x >= DBL_MIN) and finite. Zero, subnormals, negative, infinite or
// NaN arguments give meaningless results (no checks: the callers pass tau0 + age >= tau0 > 0).
#pragma once

#include <bit>
#include <cstdint>

namespace md {

inline double fast_log(double x) {
  constexpr double ln2_hi = 0x1.62e42p-1;              // ln 2 rounded down to 20 bits
  constexpr double ln2_lo = 0x1.fdf473de6af28p-22;     // ln 2 - ln2_hi, to double precision
  constexpr double sqrt2 = 0x1.6a09e667f3bcdp+0;
  constexpr double two52 = 4503599627370496.0;         // 2^52
  constexpr std::uint64_t kMant = 0x000FFFFFFFFFFFFFull, kOne = 0x3FF0000000000000ull;
  const std::uint64_t b = std::bit_cast<std::uint64_t>(x);
  // Integer operations only up to f (a floating-point select would become a branch, which
  // stops the vectoriser): mantissa above that of sqrt 2 -> m / 2 and exponent + 1.
  const std::uint64_t mant = b & kMant;
  const std::uint64_t big = mant > (std::bit_cast<std::uint64_t>(sqrt2) & kMant) ? 1 : 0;
  const double m = std::bit_cast<double>(mant | (kOne - (big << 52)));  // in [sqrt(1/2), sqrt(2))
  // the exponent as a double without an integer conversion (AVX2 has none for 64 bits):
  // 2^52 + k has k in its low mantissa bits
  const double e = (std::bit_cast<double>(((b >> 52) + big) | 0x4330000000000000ull) - two52) - 1023.0;
  const double f = m - 1.0;  // exact (Sterbenz)
  const double s = f / (2.0 + f);
  const double z = s * s;
  // R(z) by Estrin's scheme (independent products: half the latency of Horner's)
  const double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const double r =
      z * (((2.0 / 3 + z * (2.0 / 5)) + z2 * (2.0 / 7 + z * (2.0 / 9))) +
           z4 * ((2.0 / 11 + z * (2.0 / 13)) + z2 * (2.0 / 15 + z * (2.0 / 17))) + z8 * (2.0 / 19));
  const double hfsq = 0.5 * f * f;
  return e * ln2_hi - ((hfsq - (s * (hfsq + r) + e * ln2_lo)) - f);
}

}  // namespace md
