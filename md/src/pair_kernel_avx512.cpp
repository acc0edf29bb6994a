// md/src/pair_kernel_avx512.cpp -- the blend zone's compaction by AVX-512 compress instructions.
#include "md/fast_log.hpp"
#include "md/src/internal.hpp"
#include "md/src/kernel.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace md {

#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__GNUC__) && !defined(__clang__)
#define MD_LOG_ZONE_V4 1
// log_zone for AVX-512 CPUs (x86-64-v4): the compaction, which has a loop-carried count and
// does not vectorise, by compress instructions, 8 entries at a time (the register form: the
// memory form is microcoded on AMD Zen 4). The zone's indices and ages are written in entry
// order, as by the scalar loop; the log loop is the same source as log_zone's, so the same
// bits. Each 8-lane store starts at k <= q and ends by q + 8 <= m: inside the buffer.
__attribute__((target("arch=x86-64-v4"))) int log_zone_v4(int m, const Geometry& g,
                                                          EntryBuffer& __restrict B) {
  int k = 0, q = 0;
  const __m512d zero = _mm512_setzero_pd();
  __m256i idx = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i eight = _mm256_set1_epi32(8);
  for (; q + 8 <= m; q += 8) {
    const __mmask8 z = _mm512_cmp_pd_mask(_mm512_load_pd(B.pb + q), zero, _CMP_GT_OQ);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(B.zone + k), _mm256_maskz_compress_epi32(z, idx));
    _mm512_storeu_pd(B.gv + k, _mm512_maskz_compress_pd(z, _mm512_load_pd(B.age + q)));
    k += __builtin_popcount(static_cast<unsigned>(z));
    idx = _mm256_add_epi32(idx, eight);
  }
  for (; q < m; ++q) {
    B.zone[k] = q, B.gv[k] = B.age[q];
    k += B.pb[q] > 0.0 ? 1 : 0;
  }
  const aging::Logarithmic law = g.log_law;  // the same source as log_zone's, so the same bits
  const double lt0 = g.log_tau0;
  for (int j = 0; j < k; ++j) B.gv[j] = law.value_fast_with(B.gv[j], lt0, fast_log);
  return k;
}
#endif

}  // namespace md
