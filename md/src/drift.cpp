// md/src/drift.cpp -- the first half of velocity Verlet, vectorised.
#include <bit>
#include <cstdint>
#include <limits>

#include "md/src/internal.hpp"
#include "md/src/kernel.hpp"

namespace md {
namespace {

#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__GNUC__) && !defined(__clang__)
#define MD_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define MD_CLONES
#endif

// The drift (see Drift) of the particles [i0, i1), in a loop without branches
// (LeesEdwardsBox::wrap is written with selects), so that it vectorises. The two maxima are
// reduced as the bits of non-negative doubles, which order like int64 (a vectorisable
// reduction; max is exact, so the order changes nothing): move2 is the largest |v dt|^2 (+inf
// for a NaN), disp2 the largest non-affine displacement^2 (a NaN ignored, as by std::max).
// kInPlace: reads and writes the arrays x.. (x0.. unused), else reads x0.. and writes x...
template <bool kInPlace>
inline __attribute__((always_inline)) void drift_body(
    std::size_t i0, std::size_t i1, const Drift& d, const double* __restrict fx,
    const double* __restrict fy, double* __restrict x, double* __restrict y,
    double* __restrict vx, double* __restrict vy, double* __restrict refx,
    double* __restrict refy, const double* __restrict x0, const double* __restrict y0,
    const double* __restrict vx0, const double* __restrict vy0, const double* __restrict refx0,
    const double* __restrict refy0, double& move2, double& disp2) {
  const double dt = d.dt, half = d.half, sx = d.sx, sy = d.sy, rdt = d.rdt, hly = d.hly;
  const LeesEdwardsBox box = d.box;
  const double inf = std::numeric_limits<double>::infinity();
  std::int64_t bm = std::bit_cast<std::int64_t>(move2), bd = std::bit_cast<std::int64_t>(disp2);
  for (std::size_t i = i0; i < i1; ++i) {
    double pvx = (kInPlace ? vx[i] : vx0[i]) + half * fx[i];
    const double pvy = (kInPlace ? vy[i] : vy0[i]) + half * fy[i];
    const double mx = pvx * dt, my = pvy * dt;
    double m2 = mx * mx + my * my;
    m2 = m2 != m2 ? inf : m2;
    const std::int64_t b2 = std::bit_cast<std::int64_t>(m2);
    bm = bm < b2 ? b2 : bm;
    double px = ((kInPlace ? x[i] : x0[i]) + mx) * sx;
    double py = ((kInPlace ? y[i] : y0[i]) + my) * sy;
    double ry = (kInPlace ? refy[i] : refy0[i]) * sy;
    double rx = (kInPlace ? refx[i] : refx0[i]) * sx + rdt * (ry - hly);
    double shx, shy;
    box.wrap(px, py, pvx, shx, shy);
    rx += shx;
    ry += shy;
    x[i] = px, y[i] = py, vx[i] = pvx, vy[i] = pvy, refx[i] = rx, refy[i] = ry;
    const double ex = px - rx, ey = py - ry;
    double e2 = ex * ex + ey * ey;
    e2 = e2 != e2 ? 0.0 : e2;
    const std::int64_t be = std::bit_cast<std::int64_t>(e2);
    bd = bd < be ? be : bd;
  }
  move2 = std::bit_cast<double>(bm), disp2 = std::bit_cast<double>(bd);
}

}  // namespace

// move2, disp2: in and out, >= 0 (the running maxima)
MD_CLONES void drift_in_place(std::size_t i0, std::size_t i1, const Drift& d,
                              const double* __restrict fx, const double* __restrict fy,
                              const Drift::Arrays& a, double& move2, double& disp2) {
  drift_body<true>(i0, i1, d, fx, fy, a.x, a.y, a.vx, a.vy, a.refx, a.refy, nullptr, nullptr,
                   nullptr, nullptr, nullptr, nullptr, move2, disp2);
}
MD_CLONES void drift_into(std::size_t i0, std::size_t i1, const Drift& d,
                          const double* __restrict fx, const double* __restrict fy,
                          const Drift::Arrays& from, const Drift::Arrays& to, double& move2,
                          double& disp2) {
  drift_body<false>(i0, i1, d, fx, fy, to.x, to.y, to.vx, to.vy, to.refx, to.refy, from.x,
                    from.y, from.vx, from.vy, from.refx, from.refy, move2, disp2);
}

}  // namespace md
