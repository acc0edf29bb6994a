// md/src/pair_kernel.cpp -- the pair kernel: minimum image, contact test, repulsion, dashpot,
// contact clocks, the aging attraction, per-entry stress terms, per-particle sums.
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "md/evaluators.hpp"
#include "md/fast_log.hpp"
#include "md/src/internal.hpp"
#include "md/src/kernel.hpp"

namespace md {
namespace {

// ---------------------------------------------------------------------------------------------
// The force pass: for every particle, gather the forces of its neighbours (full list); update
// the contact clocks; accumulate the pair stress per block. Then the second half kick and the
// kinetic stress. age_dt is the time by which existing contacts age (0 on a recomputation).

// kG: the aging attraction. 0: none (the blend factor pb, two divisions per entry, is not
// computed); 1: constant G, added here for every entry, branch free (entries outside the blend
// zone have pb = 0 and add a zero force); 2: any law, through pb, dx, dy stored for the scalar
// loop of force_range; 3: the logarithmic law, the same and the ages, for log_zone (below). The overlap check needs no division either: t[7] is
// 0 for a contact with d < lim S (lim = md.min_distance_ratio), else 1; the exact ratio is
// computed only then.
template <int kG, bool kStress>
inline __attribute__((always_inline)) void entry_math_body(
    int m, const Geometry& g, const std::int32_t* __restrict own, const std::int32_t* __restrict nbr,
    const double* __restrict x, const double* __restrict y, const double* __restrict vx,
    const double* __restrict vy, const double* __restrict r, EntryBuffer& __restrict B,
    double* __restrict pfx, double* __restrict pfy, double* __restrict formed, double clock,
    double* __restrict sums) {
  const double lim2 = g.lim2;
  const AgingWell well = g.well;
  for (int q = 0; q < m; ++q) {
    const std::int32_t i = own[q], j = nbr[q];
    double dx = x[j] - x[i], dy = y[j] - y[i];
    const double jv = LeesEdwardsBox::minimum_image_of(dx, dy, g.lx, g.ly, g.hlx, g.hly, g.off) * g.jump;
    const double r2 = dx * dx + dy * dy;
    const double sij = r[i] + r[j];
    const double touch = r2 < sij * sij ? 1.0 : 0.0;
    const double d = std::sqrt(r2);
    const double fr = touch * SoftDiskElastic::radial_factor(d, sij);  // V_el'(d)/d
    double fxd, fyd;
    ContactDashpot{touch * g.c}.evaluate(vx[j] + jv - vx[i], vy[j] - vy[i], fxd, fyd);
    // the aging well's V_ag'(d)/d in its blend zone (to be multiplied by G), 0 elsewhere
    double pb = 0.0;
    if constexpr (kG != 0) {
      const double inblend = (d > well.alpha * sij ? 1.0 : 0.0) * touch;
      pb = inblend * well.radial_factor(d, sij);
    }
    // contact clock: started when the contact forms, reset (kOpen) when it opens
    const double f0 = formed[q];
    const double f1 = touch != 0.0 ? (f0 == kOpen ? clock : f0) : kOpen;
    formed[q] = f1;
    const double fxc = fr * dx, fyc = fr * dy;
    double px = fxc + fxd, py = fyc + fyd;
    double fxa = 0.0, fya = 0.0;  // the aging attraction G V_ag'(d)/d (dx, dy)
    if constexpr (kG == 1) {
      const double fa = g.g_const * pb;
      fxa = fa * dx, fya = fa * dy;
      px += fxa, py += fya;
    } else if constexpr (kG >= 2) {
      B.pb[q] = pb, B.dx[q] = dx, B.dy[q] = dy;
      if constexpr (kG == 3) B.age[q] = clock - f1;  // -inf where not in contact (never read)
    }
    pfx[q] = px;
    pfy[q] = py;
    B.t[kTouch][q] = touch;
    if constexpr (kStress) {
      B.t[kIntXX][q] = fxc * dx + fxa * dx, B.t[kIntXY][q] = fxc * dy + fxa * dy, B.t[kIntYY][q] = fyc * dy + fya * dy;
      B.t[kDissXX][q] = fxd * dx, B.t[kDissXY][q] = fxd * dy, B.t[kDissYX][q] = fyd * dx, B.t[kDissYY][q] = fyd * dy;
    }
    B.t[kNotTooClose][q] = r2 < lim2 * (sij * sij) ? 0.0 : 1.0;  // lim < 1: only contacts can be flagged
  }
  double mn[kLanes] = {1.0, 1.0, 1.0, 1.0};
  {
    int q = 0;
    for (; q + kLanes <= m; q += kLanes)
      for (int l = 0; l < kLanes; ++l) mn[l] = B.t[kNotTooClose][q + l] < mn[l] ? B.t[kNotTooClose][q + l] : mn[l];
    for (; q < m; ++q) mn[0] = B.t[kNotTooClose][q] < mn[0] ? B.t[kNotTooClose][q] : mn[0];
  }
  for (int l = 0; l < kLanes; ++l) sums[kNotTooClose] = mn[l] < sums[kNotTooClose] ? mn[l] : sums[kNotTooClose];
  // stress sums in kLanes explicit partial sums (same order whatever the vector width)
  auto lane_sum = [&](int c) {
    double acc[kLanes] = {0.0, 0.0, 0.0, 0.0};
    int q = 0;
    for (; q + kLanes <= m; q += kLanes)
      for (int l = 0; l < kLanes; ++l) acc[l] += B.t[c][q + l];
    for (; q < m; ++q) acc[q % kLanes] += B.t[c][q];
    sums[c] += (acc[0] + acc[1]) + (acc[2] + acc[3]);
  };
  if constexpr (kStress)
    for (int c : {kIntXX, kIntXY, kIntYY, kDissXX, kDissXY, kDissYX, kDissYY}) lane_sum(c);
  lane_sum(kTouch);
}

#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__GNUC__) && !defined(__clang__)
#define MD_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define MD_CLONES
#endif
// One runtime-dispatched (AVX-512 / AVX2 / default) entry point per instantiation of the pair kernel:
// target_clones is applied to these plain functions, not to the template itself.
#define MD_ENTRY_MATH(name, kG, kStress)                                                         \
  MD_CLONES void name(int m, const Geometry& g, const std::int32_t* __restrict own,             \
      const std::int32_t* __restrict nbr, const double* __restrict x, const double* __restrict y, \
      const double* __restrict vx, const double* __restrict vy, const double* __restrict r,     \
      EntryBuffer& __restrict B, double* __restrict pfx, double* __restrict pfy,                \
      double* __restrict formed, double clock, double* __restrict sums) {                       \
    entry_math_body<kG, kStress>(m, g, own, nbr, x, y, vx, vy, r, B, pfx, pfy, formed, clock,   \
                                 sums);                                                         \
  }
MD_ENTRY_MATH(entry_math_plain, 0, true)
MD_ENTRY_MATH(entry_math_plain_nostress, 0, false)
MD_ENTRY_MATH(entry_math_const, 1, true)
MD_ENTRY_MATH(entry_math_const_nostress, 1, false)
MD_ENTRY_MATH(entry_math_law, 2, true)
MD_ENTRY_MATH(entry_math_law_nostress, 2, false)
MD_ENTRY_MATH(entry_math_log, 3, true)
MD_ENTRY_MATH(entry_math_log_nostress, 3, false)

// The logarithmic law for the entries of the blend zone (about a quarter of the entries of an
// aged packing): their indices gathered without a branch, then G = g0 + (log(tau0 + age) -
// log tau0) for each, by md::fast_log in a loop that vectorises (AVX-512 and AVX2 clones; the
// same bits on all three). Returns the number of zone entries (B.zone[0..k), B.gv[0..k)).
MD_CLONES int log_zone(int m, const Geometry& g, EntryBuffer& __restrict B) {
  int k = 0;
  for (int q = 0; q < m; ++q) {
    B.zone[k] = q;
    k += B.pb[q] > 0.0 ? 1 : 0;  // pb >= 0; one comparison, no NaN test
  }
  for (int j = 0; j < k; ++j) B.gv[j] = B.age[B.zone[j]];  // gathered first: the log loop then
  const aging::Logarithmic law = g.log_law;  // reads contiguous data and vectorises
  const double lt0 = g.log_tau0;
  for (int j = 0; j < k; ++j) B.gv[j] = law.value_fast_with(B.gv[j], lt0, fast_log);
  return k;
}
#undef MD_ENTRY_MATH

#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__GNUC__) && !defined(__clang__)
#define MD_LOG_ZONE_V4 1
const bool g_log_zone_v4 = __builtin_cpu_supports("x86-64-v4");
#endif
#undef MD_CLONES


// kStress: accumulate the pair stress (off on steps that need no stress; the forces, clocks,
// contact count and overlap flag are the same bits either way)
// noinline: inlined into run_forces (all eight instantiations) it made the step 2 % slower on one
// thread and 4 % on two (measured A/B pairs), presumably by register allocation and code layout.
// The batch's pair forces stay in B. Each is added to its own particle's force and, for a
// partner in a scatter block (a.scatter), to the partner's accumulator, while the batch is in
// cache: in entry order, which is the order of the gather's sum over the reverse list, so the
// bits are the same either way. A partner in another block's gather is left its pair force per
// entry (pfx, pfy) for run_forces.
// kScatter false (a pass without scatter blocks): the kernel writes the pair forces per entry.
template <int kAging, bool kStress, bool kScatter>  // kAging 0: no attraction, 1: constant G, 2: G from the law, 3: logarithmic law
__attribute__((noinline)) void force_range(const ForceArgs& a, std::size_t i0, std::size_t i1, BlockSums& s, EntryBuffer& B) {
  const Geometry geo{.lx = a.box.lx, .ly = a.box.ly, .hlx = 0.5 * a.box.lx, .hly = 0.5 * a.box.ly,
                     .off = a.box.offset, .jump = a.box.velocity_jump(), .c = a.c,
                     .well = AgingWell{a.v0, a.alpha}, .lim2 = a.lim2, .g_const = a.g_const,
                     .log_law = a.log_law, .log_tau0 = a.log_tau0};
  const double hly = geo.hly, rate = a.box.rate;
  const double clock = a.clock;
  const std::int32_t* __restrict start = a.start;
  double* __restrict formed = a.formed;
  double* __restrict pfx = a.pfx;
  double* __restrict pfy = a.pfy;
  double sums[kSlots] = {};
  sums[kNotTooClose] = 1.0;
  double ag[3] = {0, 0, 0};  // aging's share of the interaction stress: xx, xy, yy
  std::size_t i = i0;
  while (i < i1) {
    // the batch: particles [ib, iend), entries [e0, e1) with e1 - e0 <= kBuf
    const std::size_t ib = i;
    const std::int32_t e0 = start[ib];
    while (i < i1 && start[i + 1] - e0 <= kBuf) {
      for (std::int32_t e = start[i]; e < start[i + 1]; ++e) B.own[e - e0] = static_cast<std::int32_t>(i);
      ++i;
    }
    const std::size_t iend = i;
    const int m = start[iend] - e0;
    constexpr auto kernel = kAging == 0 ? (kStress ? entry_math_plain : entry_math_plain_nostress)
                          : kAging == 1 ? (kStress ? entry_math_const : entry_math_const_nostress)
                          : kAging == 2 ? (kStress ? entry_math_law : entry_math_law_nostress)
                                        : (kStress ? entry_math_log : entry_math_log_nostress);
    double* __restrict bx = kScatter ? B.fx : pfx + e0;  // the batch's pair forces, by q = e - e0
    double* __restrict by = kScatter ? B.fy : pfy + e0;
    kernel(m, geo, B.own, a.nbr + e0, a.x, a.y, a.vx, a.vy, a.r, B, bx, by, formed + e0, clock, sums);
    // the aging attraction G V_ag' of blend-zone entry q (the zone entries in order)
    auto attract = [&](int q, double g) {
      const double fr = g * B.pb[q], dx = B.dx[q], dy = B.dy[q];
      const double fx = fr * dx, fy = fr * dy;
      bx[q] += fx;
      by[q] += fy;
      if constexpr (kStress) ag[0] += fx * dx, ag[1] += fx * dy, ag[2] += fy * dy;
    };
    if constexpr (kAging == 3) {  // the logarithmic law, G vectorised by log_zone
#ifdef MD_LOG_ZONE_V4
      const int k = g_log_zone_v4 ? log_zone_v4(m, geo, B) : log_zone(m, geo, B);
#else
      const int k = log_zone(m, geo, B);
#endif
      for (int j = 0; j < k; ++j) attract(B.zone[j], B.gv[j]);
    }
    if constexpr (kAging == 2)  // any other law, G entry by entry
      for (int q = 0; q < m; ++q)
        if (B.pb[q] != 0.0) attract(q, a.aging->value(clock - formed[e0 + q]));
    // per-particle sums, in list order
    for (std::size_t p = ib; p < iend; ++p) {
      double fxi = 0.0, fyi = 0.0;
      for (std::int32_t e = start[p]; e < start[p + 1]; ++e) {
        const double px = bx[e - e0], py = by[e - e0];
        fxi += px;
        fyi += py;
        if constexpr (kScatter) {
          const auto j = static_cast<std::uint32_t>(a.nbr[e]);
          if (a.scatter[j / kBlock]) {
            a.accx[j] += px;
            a.accy[j] += py;
          } else {
            pfx[e] = px;
            pfy[e] = py;
          }
        }
      }
      if (a.drag > 0.0) {
        fxi -= a.drag * (a.vx[p] - LeesEdwardsBox::flow_at(rate, a.y[p], hly));
        fyi -= a.drag * a.vy[p];
      }
      a.fx[p] = fxi;
      a.fy[p] = fyi;
    }
  }
  s.ixx += sums[kIntXX] + ag[0], s.ixy += sums[kIntXY] + ag[1], s.iyx += sums[kIntXY] + ag[1];
  s.iyy += sums[kIntYY] + ag[2];
  s.dxx += sums[kDissXX], s.dxy += sums[kDissXY], s.dyx += sums[kDissYX], s.dyy += sums[kDissYY];
  s.contacts += static_cast<std::int64_t>(sums[kTouch]);
  s.min_ratio2 = sums[kNotTooClose];
}


}  // namespace

ForceRangeFn force_range_for(AgingTerm term, bool stress, bool scatter) {
  auto pick = [&](auto kS) -> ForceRangeFn {
    constexpr bool s = decltype(kS)::value;
    switch (term) {
      case AgingTerm::none: return stress ? &force_range<0, true, s> : &force_range<0, false, s>;
      case AgingTerm::constant: return stress ? &force_range<1, true, s> : &force_range<1, false, s>;
      case AgingTerm::law: return stress ? &force_range<2, true, s> : &force_range<2, false, s>;
      case AgingTerm::logarithmic: break;
    }
    return stress ? &force_range<3, true, s> : &force_range<3, false, s>;
  };
  return scatter ? pick(std::true_type{}) : pick(std::false_type{});
}

}  // namespace md
