// md/src/engine.cpp -- neighbour lists, the force pass, velocity Verlet, barostat, state I/O.
#include "md/engine.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <numeric>
#include <sstream>
#include <thread>
#include <type_traits>

#include "core/threads.hpp"
#include "md/fast_log.hpp"
#include "core/validate.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace md {

namespace {

// Fixed block size of the deterministic reductions: each block is summed in index order and
// blocks are summed in block order, whatever the thread count.
constexpr std::size_t kBlock = 256;
// longest neighbour row (the force pass buffers whole rows)
constexpr std::int32_t kMaxRow = 512;
// formed_ value of a list entry that is not in contact
constexpr double kOpen = std::numeric_limits<double>::infinity();

// Threads for a loop over n particles: small systems run on one thread (a fork/join per loop
// costs more than it saves, badly so when the cores are shared). Results do not depend on it.
constexpr std::size_t kParallelMin = 2048;
// The pair pass scatters the pair forces into their partners' sums from this size on (see
// force_range and set_scatter_threshold). Measured on one core of the 2-vCPU EPYC VM, scatter against the gather from
// per-entry forces: 0.945 at N = 3000, 0.95 at 6000 (where the whole state still sits in
// cache), 1.12 at 9000, 1.24 at 12000, 1.13 at 27000-30000. The bits are the same either way.
std::atomic<std::size_t> g_scatter_min{8192};
std::atomic<std::ptrdiff_t> g_split{-1};  // set_thread_split: < 0 adaptive
int nthreads_for(std::size_t n) {
#ifdef _OPENMP
  return n < kParallelMin ? 1 : std::max(1, core::threads());
#else
  (void)n;
  return 1;  // built without OpenMP: every loop on the calling thread
#endif
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
void Params::validate(const std::string& prefix) const {
  core::require(std::isfinite(dt) && dt > 0.0, prefix + "dt", dt, "must be > 0");
  core::require(std::isfinite(damping) && damping >= 0.0, prefix + "damping", damping, "must be >= 0");
  core::require(std::isfinite(v0) && v0 >= 0.0, prefix + "v0", v0, "must be >= 0");
  core::require(std::isfinite(alpha) && alpha > 0.0 && alpha < 1.0, prefix + "alpha", alpha, "must be in (0, 1)");
  core::require(std::isfinite(skin) && skin > 0.0, prefix + "skin", skin, "must be > 0");
  core::require(std::isfinite(drag) && drag >= 0.0, prefix + "drag", drag, "must be >= 0");
  core::require(std::isfinite(pressure) && pressure > 0.0, prefix + "pressure", pressure, "must be > 0");
  core::require(std::isfinite(barostat_tau) && barostat_tau > 0.0, prefix + "barostat_tau", barostat_tau, "must be > 0");
  core::require(std::isfinite(barostat_modulus) && barostat_modulus > 0.0, prefix + "barostat_modulus", barostat_modulus, "must be > 0");
  core::require(std::isfinite(max_step_move) && max_step_move > 0.0, prefix + "max_step_move", max_step_move, "must be > 0");
  core::require(std::isfinite(max_kinetic) && max_kinetic > 0.0, prefix + "max_kinetic", max_kinetic, "must be > 0");
  core::require(min_distance_ratio >= 0.0 && min_distance_ratio < 1.0, prefix + "min_distance_ratio", min_distance_ratio, "must be in [0, 1)");
}

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &fx, &fy, &radius}) v->assign(n, 0.0);
  id.resize(n);
  std::iota(id.begin(), id.end(), 0);
  tracer.assign(n, 0);
}

void set_scatter_threshold(std::size_t n) { g_scatter_min.store(n); }
void set_thread_split(std::ptrdiff_t first_of_thread1) { g_split.store(first_of_thread1); }
std::size_t scatter_threshold() { return g_scatter_min.load(); }

double stable_dt_estimate(const Params& p, double g_max, double s_min) {
  AgingWell w{p.v0, p.alpha};
  const double k = 2.0 + g_max * w.max_curvature(s_min);
  return std::sqrt(2.0 / k);
}

// ---------------------------------------------------------------------------------------------
Engine::Engine(Params params, aging::Aging aging, Particles particles, LeesEdwardsBox box)
    : params_(params), aging_(std::move(aging)), p_(std::move(particles)), box_(box) {
  const std::size_t n = p_.size();
  if (p_.radius.size() != n || p_.vx.size() != n || p_.id.size() != n)
    throw core::Error("md: particle arrays of unequal length");
  p_.fx.assign(n, 0.0);
  p_.fy.assign(n, 0.0);
  if (p_.tracer.size() != n) p_.tracer.assign(n, 0);
  box_.offset -= box_.lx * std::floor(box_.offset / box_.lx + 0.5);
  for (std::size_t i = 0; i < n; ++i) {
    double sx, sy;
    box_.wrap(p_.x[i], p_.y[i], p_.vx[i], sx, sy);
  }
#ifdef _OPENMP
  omp_set_dynamic(0);  // the step's single parallel region needs its full team
#endif
  formed_.clear();
  build_list(true);
  compute_forces_and_kick(false);
}

void Engine::set_params(const Params& p) {
  const bool cutoff_changed = p.skin != params_.skin;
  params_ = p;
  drifted_ahead_ = false;  // dt or the barostat may have changed
  if (cutoff_changed) build_list(true);
}

void Engine::refresh() {
  build_list(true);
  compute_forces_and_kick(false);
}

// ---------------------------------------------------------------------------------------------
// Neighbour list: cell list with cells at least r_list wide, each particle searching the three
// cell rows around it; rows across the y boundary are searched at the x shifted by the offset.
void Engine::build_list(bool sort) {
  const std::size_t n = p_.size();
  double rmax = 0.0;
  for (double r : p_.radius) rmax = std::max(rmax, r);
  const double rc = 2.0 * rmax + params_.skin;
  list_cutoff_max_ = rc;
  const int ncx = static_cast<int>(std::floor(box_.lx / rc));
  const int ncy = static_cast<int>(std::floor(box_.ly / rc));
  if (ncx < 3 || ncy < 3)
    throw core::Error("md: the box (" + num(box_.lx) + " x " + num(box_.ly) +
                      ") is smaller than three neighbour cells of width 2 R_max + skin = " + num(rc) +
                      "; use more particles");
  const double wx = box_.lx / ncx, wy = box_.ly / ncy;
  const int ncell = ncx * ncy;

  auto cell_of = [&](double x, double y) {
    int cx = std::min(static_cast<int>(x / wx), ncx - 1);
    int cy = std::min(static_cast<int>(y / wy), ncy - 1);
    cx = std::max(cx, 0);
    cy = std::max(cy, 0);
    return cy * ncx + cx;
  };

  // Every buffer below lives in scratch_ and is reused: a rebuild allocates nothing once the
  // buffers have grown (fresh allocations cost page faults, the larger part of a rebuild).
  ListScratch& w = scratch_;
  // The old list keeps the contact clocks until they are carried over (swapped, not copied).
  const bool carry = !formed_.empty();
  w.old_start.swap(nbr_start_), w.old_nbr.swap(nbr_), w.old_formed.swap(formed_);

  // Counting sort by cell (stable in index).
  w.cell.resize(n);
  w.cell_start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    w.cell[i] = cell_of(p_.x[i], p_.y[i]);
    ++w.cell_start[w.cell[i] + 1];
  }
  for (int c = 0; c < ncell; ++c) w.cell_start[c + 1] += w.cell_start[c];
  w.order.resize(n);
  w.fill.assign(w.cell_start.begin(), w.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) w.order[w.fill[w.cell[i]]++] = static_cast<std::int32_t>(i);
  const std::int32_t* cell_start = w.cell_start.data();
  const std::int32_t* cell_members;  // particle indices by cell (after sorting: identity)
  w.inv.resize(n);                   // old index -> new index
  if (sort) {
    // Permute every per-particle array into cell order.
    auto permute = [&](auto& v, auto& tmp) {
      tmp.resize(n);
      for (std::size_t k = 0; k < n; ++k) tmp[k] = v[w.order[k]];
      v.swap(tmp);
    };
    permute(p_.x, w.dbl), permute(p_.y, w.dbl), permute(p_.vx, w.dbl), permute(p_.vy, w.dbl);
    permute(p_.fx, w.dbl), permute(p_.fy, w.dbl), permute(p_.radius, w.dbl);
    permute(p_.id, w.i32), permute(p_.tracer, w.u8);
    for (std::size_t k = 0; k < n; ++k) w.inv[w.order[k]] = static_cast<std::int32_t>(k);
    w.members.resize(n);
    std::iota(w.members.begin(), w.members.end(), 0);
    cell_members = w.members.data();
  } else {
    std::iota(w.inv.begin(), w.inv.end(), 0);
    cell_members = w.order.data();
  }

  // Candidate rows, each sorted by neighbour index.
  std::size_t cap = std::max<std::size_t>(w.row_cap, 32);
  std::vector<std::int32_t>& count = w.count;
  count.resize(n);
  const double skin = params_.skin;
  const int nt = nthreads_for(n);
  (void)nt;  // used by the pragmas only
  for (;;) {
    if (w.rows.size() < n * cap) w.rows.resize(n * cap);  // never read before written
    std::int32_t* rows = w.rows.data();
    bool overflow = false;
#pragma omp parallel for schedule(static) num_threads(nt) reduction(|| : overflow)
    for (std::size_t i = 0; i < n; ++i) {
      const double xi = p_.x[i], yi = p_.y[i], ri = p_.radius[i];
      const int cyi = std::min(static_cast<int>(yi / wy), ncy - 1);
      std::int32_t* row = rows + i * cap;
      std::size_t m = 0;
      for (int dyc = -1; dyc <= 1; ++dyc) {
        int cy = cyi + dyc;
        double xc = xi;  // x at which to search the row
        if (cy >= ncy) {
          cy -= ncy;
          xc = xi - box_.offset;  // row 0 seen above: images at x + offset
        } else if (cy < 0) {
          cy += ncy;
          xc = xi + box_.offset;  // top row seen below: images at x - offset
        }
        const int cx0 = static_cast<int>(std::floor((xc - rc) / wx));
        const int cx1 = static_cast<int>(std::floor((xc + rc) / wx));
        for (int cxr = cx0; cxr <= cx1; ++cxr) {
          int cx = cxr % ncx;
          if (cx < 0) cx += ncx;
          const int c = cy * ncx + cx;
          std::int32_t q = cell_start[c];
          const std::int32_t qend = cell_start[c + 1];
          // sorted by cell, the members of a cell are consecutive indices: skip those <= i
          if (sort) q = std::max(q, static_cast<std::int32_t>(i) + 1);
          for (; q < qend; ++q) {
            const std::int32_t j = cell_members[q];
            if (static_cast<std::size_t>(j) <= i) continue;  // half list: j > i
            double dx = p_.x[j] - xi, dy = p_.y[j] - yi;
            box_.minimum_image(dx, dy);
            const double cut = ri + p_.radius[j] + skin;
            if (dx * dx + dy * dy < cut * cut) {
              if (m < cap) row[m] = j;
              ++m;
            }
          }
        }
      }
      if (m > cap) overflow = true;
      count[i] = static_cast<std::int32_t>(m);
      if (m <= cap) std::sort(row, row + m);
    }
    if (!overflow) break;
    cap *= 2;
  }
  w.row_cap = cap;

  nbr_start_.resize(n + 1);
  nbr_start_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (count[i] > kMaxRow)
      throw core::Error("md: disk " + std::to_string(p_.id[i]) + " has " + std::to_string(count[i]) +
                        " neighbours within R_i + R_j + skin (more than " + std::to_string(kMaxRow) +
                        "): the configuration is degenerate");
    nbr_start_[i + 1] = nbr_start_[i] + count[i];
  }
  nbr_.resize(nbr_start_[n]);
  formed_.assign(nbr_start_[n], kOpen);
  {
    const std::int32_t* rows = w.rows.data();
#pragma omp parallel for schedule(static) num_threads(nt)
    for (std::size_t i = 0; i < n; ++i)
      std::copy_n(rows + i * cap, count[i], nbr_.begin() + nbr_start_[i]);
  }
  build_reverse();

  // Carry the clocks over: each old contact (i, j), mapped to its new indices, is looked up in
  // the new row of the smaller one (rows are sorted and short). Every new entry receives at most
  // one clock, so the loop may run in parallel. A contact missing from the new list cannot
  // happen (it is within S < S + skin).
  if (carry) {
    const std::int32_t* os = w.old_start.data();
    const std::int32_t* on = w.old_nbr.data();
    const double* of = w.old_formed.data();
    const std::int32_t* inv = w.inv.data();
    const std::size_t n_old = w.old_start.size() - 1;
#pragma omp parallel for schedule(static) num_threads(nt)
    for (std::size_t oi = 0; oi < n_old; ++oi)
      for (std::int32_t k = os[oi]; k < os[oi + 1]; ++k) {
        if (of[k] == kOpen) continue;
        const std::int32_t a = inv[oi], b = inv[on[k]];
        const std::int32_t lo = std::min(a, b), hi = std::max(a, b);
        const std::int32_t* r0 = nbr_.data() + nbr_start_[lo];
        const std::int32_t* r1 = nbr_.data() + nbr_start_[lo + 1];
        const std::int32_t* it = std::lower_bound(r0, r1, hi);
        if (it != r1 && *it == hi) formed_[it - nbr_.data()] = of[k];
      }
  }

  refx_.assign(p_.x.begin(), p_.x.end());
  refy_.assign(p_.y.begin(), p_.y.end());
  strain_since_build_ = 0.0;
  log_scale_since_build_ = 0.0;
  ++rebuilds_;
}

// For each particle, the half-list entries that name it as the partner j, ordered by entry.
void Engine::build_reverse() {
  const std::size_t n = p_.size();
  rev_start_.assign(n + 1, 0);
  for (std::int32_t j : nbr_) ++rev_start_[j + 1];
  for (std::size_t i = 0; i < n; ++i) rev_start_[i + 1] += rev_start_[i];
  rev_.resize(nbr_.size());
  std::vector<std::int32_t>& fill = scratch_.fill;
  fill.assign(rev_start_.begin(), rev_start_.end() - 1);
  // by owner, in entry order; block_min_owner_: the lowest owner of an entry naming the block
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  block_min_owner_.assign(nb, std::numeric_limits<std::int32_t>::max());
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t e = nbr_start_[i]; e < nbr_start_[i + 1]; ++e) {
      const std::int32_t j = nbr_[e];
      rev_[fill[j]++] = e;
      std::int32_t& m = block_min_owner_[j / kBlock];
      m = std::min(m, static_cast<std::int32_t>(i));
    }
  pfx_.resize(nbr_.size());  // every entry is written by the force pass before it is read
  pfy_.resize(nbr_.size());
  accx_.assign(n, 0.0);  // zero between force passes (each gather reads and clears it)
  accy_.assign(n, 0.0);
}

bool Engine::needs_rebuild(double max_disp2) const {
  const double affine = (std::abs(strain_since_build_) + log_scale_since_build_) * list_cutoff_max_;
  return 2.0 * std::sqrt(max_disp2) + affine >= 0.98 * params_.skin;
}

// ---------------------------------------------------------------------------------------------
// The force pass: for every particle, gather the forces of its neighbours (full list); update
// the contact clocks; accumulate the pair stress per block. Then the second half kick and the
// kinetic stress. age_dt is the time by which existing contacts age (0 on a recomputation).
namespace {

struct BlockSums {
  double ixx = 0, ixy = 0, iyx = 0, iyy = 0;  // interaction: sum f_a d_b (full list: twice)
  double dxx = 0, dxy = 0, dyx = 0, dyy = 0;  // dissipative
  double kxx = 0, kxy = 0, kyy = 0, ke = 0;   // kinetic (second half kick)
  double min_ratio2 = 1.0;  // 0 if a contact has d < md.min_distance_ratio S, else 1
  std::int64_t contacts = 0;  // full list: twice
  double move2 = 0, disp2 = 0;              // the maxima of Drift over the block: this step's
  double ahead_move2 = 0, ahead_disp2 = 0;  // drift, and the next step's when done ahead
  char pad[64];
};

// The first half of velocity Verlet (drift_in_place, drift_into below), per particle: half kick,
// drift, affine scaling (sx, sy: the barostat's), wrap into the cell after this step's offset
// advance; the reference point is advected with the affine flow and shifted with the particle.
// Reads `from`, writes `to` (the same arrays for the drift in place, the DriftAhead arrays for
// the drift done ahead). move2 and disp2 keep the largest |v dt|^2 (+inf for a NaN) and the
// largest non-affine displacement^2 since the list build, for the move check and the rebuild
// test.
struct Drift {
  struct Arrays {
    double *x, *y, *vx, *vy, *refx, *refy;
  };
  double dt, half, sx, sy, rdt, hly;
  LeesEdwardsBox box;
};

struct ForceArgs {
  const double *x, *y, *vx, *vy, *r;
  double *fx, *fy;
  const std::int32_t *start, *nbr;
  double* formed;
  double *pfx, *pfy;  // per entry: the pair force on i from j (0 when not in contact)
  double *accx, *accy;  // per particle of a scatter block: the sum of the pair forces naming it
  const std::uint8_t* scatter;  // per block: 1 if the pair forces naming its particles are summed
                                // into accx/accy by the pair pass, 0 if stored per entry (pfx/pfy)
  LeesEdwardsBox box;
  double c, drag, v0, alpha, clock;
  const aging::Aging* aging;
  double g_const;  // G when the law is constant
  aging::Logarithmic log_law;  // the logarithmic law, evaluated in the pair kernel with md::fast_log
  double log_tau0;
  double lim2;  // (md.min_distance_ratio)^2: contacts below it are flagged
};

// The force pass works on batches of particles whose list entries (contiguous in the CSR list)
// fit a buffer. Pass A, element-wise over the batch's entries and free of branches (so it
// vectorises; compiled for AVX-512 (x86-64-v4) or AVX2 where the CPU has them, with the same
// IEEE results as the SSE2 clone: no FMA contraction (-ffp-contract=off), no reassociation): minimum-image separation across the sheared
// boundary, contact test d < S, the repulsion's radial factor, the dashpot with the image
// velocity, the contact clocks (formed / opened), the pair force of each entry (0 when not in
// contact; with a constant G the aging attraction included), the per-entry stress terms and
// their sums in kLanes fixed partial sums. Then, in list order (so sums depend on nothing but the
// state): the aging attraction of the other laws in its blend zone (the logarithmic law through
// log_zone's vectorised G), and the per-particle sums.
constexpr int kBuf = 512;
constexpr int kLanes = 4;  // explicit partial sums: the order is fixed by the source, not the ISA

struct EntryBuffer {
  alignas(64) double dx[kBuf], dy[kBuf], pb[kBuf];
  alignas(64) double age[kBuf], gv[kBuf];  // the logarithmic law: ages, then G of the blend zone
  alignas(64) std::int32_t zone[kBuf];     // entries in the blend zone (pb != 0), in order
  alignas(64) double t[9][kBuf];  // stress terms per entry: int xx, xy, yy; diss xx, xy, yx, yy;
                                  // 0 for a contact below md.min_distance_ratio (1 otherwise),
                                  // for the overlap check; 1 for a contact (their count)
  alignas(64) std::int32_t own[kBuf];
  alignas(64) double fx[kBuf], fy[kBuf];  // the batch's pair forces
};

struct Geometry {
  double lx, ly, hlx, hly, off, jump, c;
  double alpha, blend;  // aging blend: pb = blend (1 - u^2) / (w d) inside alpha S < d < S, blend = 1.5 V0
  double lim2;          // (md.min_distance_ratio)^2
  double g0;            // kG 1: the constant G; kG 3: g0 of the logarithmic law
  double tau0, log_tau0;  // kG 3: G = g0 + (log(tau0 + age) - log_tau0), log by md::fast_log
};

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
  const double one_m_alpha = 1.0 - g.alpha, one_p_alpha = 1.0 + g.alpha;
  const double lim2 = g.lim2;
  for (int q = 0; q < m; ++q) {
    const std::int32_t i = own[q], j = nbr[q];
    double dx = x[j] - x[i], dy = y[j] - y[i];
    // image selection as 0/1 factors (x - 0*L == x exactly, so this equals the branchy form)
    const double up = dy > g.hly ? 1.0 : 0.0, dn = dy < -g.hly ? 1.0 : 0.0;
    dy = dy - up * g.ly + dn * g.ly;
    dx = dx - up * g.off + dn * g.off;
    const double jv = (dn - up) * g.jump;
    for (int f = 0; f < 2; ++f) {
      const double hi = dx > g.hlx ? 1.0 : 0.0, lo = dx < -g.hlx ? 1.0 : 0.0;
      dx = dx - hi * g.lx + lo * g.lx;
    }
    const double r2 = dx * dx + dy * dy;
    const double sij = r[i] + r[j];
    const double touch = r2 < sij * sij ? 1.0 : 0.0;
    const double d = std::sqrt(r2);
    const double fr = touch * (2.0 * (d - sij) / d);  // SoftDiskElastic: V'(d)/d
    const double cm = touch * g.c;                    // ContactDashpot
    const double fxd = cm * (vx[j] + jv - vx[i]), fyd = cm * (vy[j] - vy[i]);
    // AgingWell blend zone factor (to be multiplied by G): V_ag'(d)/d
    double pb = 0.0;
    if constexpr (kG != 0) {
      const double w = one_m_alpha * sij;
      const double u = (one_p_alpha * sij - 2.0 * d) / w;
      const double inblend = (d > g.alpha * sij ? 1.0 : 0.0) * touch;
      pb = inblend * (g.blend * (1.0 - u * u) / (w * d));
    }
    // contact clock: started when the contact forms, reset (kOpen) when it opens
    const double f0 = formed[q];
    const double f1 = touch != 0.0 ? (f0 == kOpen ? clock : f0) : kOpen;
    formed[q] = f1;
    const double fxc = fr * dx, fyc = fr * dy;
    double px = fxc + fxd, py = fyc + fyd;
    double fxa = 0.0, fya = 0.0;  // the aging attraction G V_ag'(d)/d (dx, dy)
    if constexpr (kG == 1) {
      const double fa = g.g0 * pb;
      fxa = fa * dx, fya = fa * dy;
      px += fxa, py += fya;
    } else if constexpr (kG >= 2) {
      B.pb[q] = pb, B.dx[q] = dx, B.dy[q] = dy;
      if constexpr (kG == 3) B.age[q] = clock - f1;  // -inf where not in contact (never read)
    }
    pfx[q] = px;
    pfy[q] = py;
    B.t[8][q] = touch;
    if constexpr (kStress) {
      B.t[0][q] = fxc * dx + fxa * dx, B.t[1][q] = fxc * dy + fxa * dy, B.t[2][q] = fyc * dy + fya * dy;
      B.t[3][q] = fxd * dx, B.t[4][q] = fxd * dy, B.t[5][q] = fyd * dx, B.t[6][q] = fyd * dy;
    }
    B.t[7][q] = r2 < lim2 * (sij * sij) ? 0.0 : 1.0;  // lim < 1: only contacts can be flagged
  }
  double mn[kLanes] = {1.0, 1.0, 1.0, 1.0};
  {
    int q = 0;
    for (; q + kLanes <= m; q += kLanes)
      for (int l = 0; l < kLanes; ++l) mn[l] = B.t[7][q + l] < mn[l] ? B.t[7][q + l] : mn[l];
    for (; q < m; ++q) mn[0] = B.t[7][q] < mn[0] ? B.t[7][q] : mn[0];
  }
  for (int l = 0; l < kLanes; ++l) sums[7] = mn[l] < sums[7] ? mn[l] : sums[7];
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
    for (int c : {0, 1, 2, 3, 4, 5, 6}) lane_sum(c);
  lane_sum(8);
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
  const double g0 = g.g0, tau0 = g.tau0, lt0 = g.log_tau0;  // reads contiguous data and vectorises
  for (int j = 0; j < k; ++j) B.gv[j] = g0 + (fast_log(tau0 + B.gv[j]) - lt0);
  return k;
}
#undef MD_ENTRY_MATH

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
  const double g0 = g.g0, tau0 = g.tau0, lt0 = g.log_tau0;
  for (int j = 0; j < k; ++j) B.gv[j] = g0 + (fast_log(tau0 + B.gv[j]) - lt0);
  return k;
}
const bool g_log_zone_v4 = __builtin_cpu_supports("x86-64-v4");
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
  const Geometry geo{a.box.lx, a.box.ly, 0.5 * a.box.lx, 0.5 * a.box.ly, a.box.offset,
                     a.box.velocity_jump(), a.c, a.alpha, 1.5 * a.v0, a.lim2,
                     kAging == 1 ? a.g_const : a.log_law.g0, a.log_law.tau0, a.log_tau0};
  const double hly = geo.hly, rate = a.box.rate;
  const double clock = a.clock;
  const std::int32_t* __restrict start = a.start;
  double* __restrict formed = a.formed;
  double* __restrict pfx = a.pfx;
  double* __restrict pfy = a.pfy;
  double sums[9] = {0, 0, 0, 0, 0, 0, 0, 1.0, 0};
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
        fxi -= a.drag * (a.vx[p] - rate * (a.y[p] - hly));
        fyi -= a.drag * a.vy[p];
      }
      a.fx[p] = fxi;
      a.fy[p] = fyi;
    }
  }
  s.ixx += sums[0] + ag[0], s.ixy += sums[1] + ag[1], s.iyx += sums[1] + ag[1], s.iyy += sums[2] + ag[2];
  s.dxx += sums[3], s.dxy += sums[4], s.dyx += sums[5], s.dyy += sums[6];
  s.contacts += static_cast<std::int64_t>(sums[8]);
  s.min_ratio2 = sums[7];
}

}  // namespace

// Synchronisation inside the step's parallel region, without libgomp's barriers: those (and an
// `omp for`'s implicit one) end in a futex wake-up system call even when no thread sleeps, about
// 1.5 us on this VM, a few percent of a 2-thread step at N = 3000 each. Here a waiting thread
// spins on a shared cache line and sleeps in a futex (std::atomic::wait) only after a bounded
// spin (2^18 pauses, about 5 ms here, like libgomp's default spin; a shorter one, 0.3 ms, let
// the faster thread fall asleep at N = 30000 when one core ran slower, and lost 5-10 %); a
// release makes the system call only when a thread sleeps. Sleeping matters on shared cores: a
// thread waiting for a descheduled partner frees its core. The atomics order the memory: what
// a thread wrote before wait() or mark_done() is visible to the threads it releases.
//   wait(nt): a barrier of the whole team of nt threads.
//   mark_done(t, p) / wait_done_below(t, p): thread t has finished its pair pass of pass p / wait
//   until every thread below t has (the gather's dependence, see run_forces).
struct Engine::Team {
  struct alignas(64) Word {
    std::atomic<unsigned> v{0};
  };
  Word arrived, generation, sleepers, go;
  // per thread: the last force pass it finished (done) and began (passes); the last step of
  // run() it finished (fin)
  std::vector<Word> done, passes, fin;
  explicit Team(int nthreads)
      : done(static_cast<std::size_t>(nthreads)), passes(static_cast<std::size_t>(nthreads)),
        fin(static_cast<std::size_t>(nthreads)) {}

  // Returns once w != old.
  void await(std::atomic<unsigned>& w, unsigned old) {
    for (unsigned spin = 0; spin < (1u << 18); ++spin) {
      if (w.load(std::memory_order_acquire) != old) return;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    // seq_cst on both sides: either the releaser sees this sleeper, or this wait sees its store
    sleepers.v.fetch_add(1);
    while (w.load() == old) w.wait(old);
    sleepers.v.fetch_sub(1);
  }
  void release(std::atomic<unsigned>& w, unsigned value) {
    w.store(value);
    if (sleepers.v.load() != 0) w.notify_all();
  }
  void wait(int nt) {
    if (nt == 1) return;
    const unsigned gen = generation.v.load(std::memory_order_acquire);
    if (arrived.v.fetch_add(1, std::memory_order_acq_rel) == static_cast<unsigned>(nt - 1)) {
      arrived.v.store(0, std::memory_order_relaxed);
      release(generation.v, gen + 1);
    } else {
      await(generation.v, gen);
    }
  }
  // The steps of run(): thread 0 starts step `it` for the team (start), every other thread
  // reports it done (finish). One signal each way, not a barrier: thread 0 is the only one
  // that waits for the others to finish, and they wait for it to start the next step.
  void start(unsigned it) { release(go.v, it); }
  void await_start(unsigned it) { await(go.v, it - 1); }
  void finish(int t, unsigned it) { release(fin[t].v, it); }
  void await_finish(int nt, unsigned it) {
    for (int u = 1; u < nt; ++u) await(fin[u].v, it - 1);
  }
  // A team may run several force passes (run()): pass p of thread t is its p-th begin_pass.
  unsigned begin_pass(int t) { return passes[t].v.fetch_add(1, std::memory_order_relaxed) + 1; }
  void mark_done(int t, unsigned pass) { release(done[t].v, pass); }
  void wait_done_below(int t, unsigned pass) {
    for (int u = 0; u < t; ++u) await(done[u].v, pass - 1);
  }
};

namespace {
// The even split: the contiguous blocks [b0, b1) of thread t of nt. Every per-particle loop of a
// pass uses one split (ForcePass::bounds), so each thread keeps its particles (and their list
// entries) in its own cache.
std::pair<std::size_t, std::size_t> block_range(std::size_t nb, int t, int nt) {
  return {nb * t / nt, nb * (t + 1) / nt};
}
int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}
}  // namespace

// The split of the blocks between the threads of run(), balanced from each thread's measured
// work: on this VM the two vCPUs often run this code at different speeds for minutes (one up to
// 1.4-1.5 times slower), and an even split then runs at the slower one's pace. Every kPasses
// passes each boundary between neighbouring threads moves by one block towards the busier
// thread's side if that lowers the larger of the two predicted times by more than 3 %. The
// split changes which thread computes a block, never what is computed or in which order.
struct Engine::Balance {
  static constexpr int kPasses = 16;
  struct alignas(64) Slot {
    double busy = 0.0;  // seconds of work (waits excluded) since the last rebalance
  };
  std::vector<std::size_t> bounds;
  std::vector<Slot> busy;
  int passes = 0;
  // the split for nb blocks and nt threads (a new even one if those changed)
  void fit(std::size_t nb, int nt) {
    if (bounds.size() == static_cast<std::size_t>(nt) + 1 && bounds.back() == nb) return;
    bounds.resize(static_cast<std::size_t>(nt) + 1);
    for (int t = 0; t <= nt; ++t) bounds[t] = block_range(nb, t, nt).first;
    busy.assign(static_cast<std::size_t>(nt), Slot{});
    passes = 0;
  }
  void rebalance() {
    if (++passes < kPasses) return;
    for (std::size_t t = 0; t + 2 < bounds.size(); ++t) {
      const double n0 = static_cast<double>(bounds[t + 1] - bounds[t]);
      const double n1 = static_cast<double>(bounds[t + 2] - bounds[t + 1]);
      const double b0 = busy[t].busy, b1 = busy[t + 1].busy;
      if (n0 < 1 || n1 < 1 || b0 <= 0.0 || b1 <= 0.0) continue;
      const double now = std::max(b0, b1), c0 = b0 / n0, c1 = b1 / n1;
      if (b0 > b1 && n0 > 1 && std::max(c0 * (n0 - 1), c1 * (n1 + 1)) < 0.97 * now)
        --bounds[t + 1];
      else if (b1 > b0 && n1 > 1 && std::max(c0 * (n0 + 1), c1 * (n1 - 1)) < 0.97 * now)
        ++bounds[t + 1];
    }
    for (auto& b : busy) b.busy = 0.0;
    passes = 0;
  }
};

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One force pass, split so that step() can run it inside the parallel region of the drift:
// begin_forces (serial: arguments and the per-block sums), run_forces (called by every thread of
// an enclosing parallel region: orphaned worksharing loops), end_forces (serial: the
// block-ordered reduction into obs_).
struct Engine::ForcePass {
  ForceArgs a;
  int mode = 2;
  std::vector<BlockSums> sums;
  std::size_t n = 0, nb = 0;
  double half = 0.0, rate = 0.0, hly = 0.0;
  bool kick = false, stress = true;
  bool ahead = false;  // the gather loop also drifts the next step (no barostat)
  int nt = 1;          // the team the region is asked for
  // thread t of a team of nt owns the blocks [bounds[t], bounds[t + 1]) in every per-particle
  // loop of the pass (the even split, or the balanced one of run(): any split, the same bits)
  std::vector<std::size_t> bounds;
  Balance* balance = nullptr;  // run()'s: each thread adds its busy time to it
  // thread t's blocks (the even split if OpenMP gave the region another number of threads)
  std::pair<std::size_t, std::size_t> range(int t, int team) const {
    if (team == nt) return {bounds[t], bounds[t + 1]};
    return block_range(nb, t, team);
  }
  // per block, for a team of nt and n >= scatter_threshold(): 1 if every entry naming its
  // particles is owned in the same thread's range (block_min_owner_ >= the range's first
  // particle, the blocks gathered before the wait): the pair pass sums their pair forces
  std::vector<std::uint8_t> scatter;  // empty below the threshold
  Drift next;          // that drift (the cell after the next step's offset advance)
  Drift::Arrays now, to;  // the particles' arrays, and where the drift ahead writes
};

// Fills f, reusing its buffers (no allocation on a step once they have grown).
void Engine::begin_forces(ForcePass& f, bool kick, bool stress, Balance* balance) {
  f.n = p_.size();
  f.nb = (f.n + kBlock - 1) / kBlock;
  f.sums.assign(f.nb, BlockSums{});
  f.a = ForceArgs{p_.x.data(),  p_.y.data(),      p_.vx.data(), p_.vy.data(), p_.radius.data(),
              p_.fx.data(), p_.fy.data(),     nbr_start_.data(), nbr_.data(), formed_.data(),
              pfx_.data(),  pfy_.data(),      accx_.data(), accy_.data(), nullptr, box_,         params_.damping,  params_.drag, params_.v0,   params_.alpha,
              aging_clock_, &aging_,          0.0,          aging::Logarithmic{},         0.0,
              params_.min_distance_ratio * params_.min_distance_ratio};
  f.mode = 2;
  if (params_.v0 == 0.0) {
    f.mode = 0;
  } else if (aging_.is_constant()) {
    f.a.g_const = aging_.value(0.0);
    f.mode = f.a.g_const == 0.0 ? 0 : 1;
  } else if (const auto* l = std::get_if<aging::Logarithmic>(&aging_.law)) {
    f.a.log_law = *l, f.a.log_tau0 = fast_log(l->tau0);  // so that G(0) = g0 exactly
    f.mode = 3;
  }
  f.half = 0.5 * params_.dt;
  f.rate = box_.rate, f.hly = 0.5 * box_.ly;
  f.kick = kick, f.stress = stress;
  f.now = {p_.x.data(), p_.y.data(), p_.vx.data(), p_.vy.data(), refx_.data(), refy_.data()};
  // With a barostat the next step's scaling needs this step's full stress (the kinetic part
  // included), known only after the gather: that step drifts on its own. The drift ahead saves
  // a barrier but writes six more arrays: on one thread (no barrier to save) it lost 4 %.
  f.nt = nthreads_for(f.n);
  f.bounds.resize(static_cast<std::size_t>(f.nt) + 1);
  const std::ptrdiff_t fixed = g_split.load(std::memory_order_relaxed);
  if (balance && fixed < 0 && f.nt > 1) {
    balance->fit(f.nb, f.nt);
    f.bounds = balance->bounds;
  } else {
    for (int t = 0; t <= f.nt; ++t) f.bounds[t] = block_range(f.nb, t, f.nt).first;
    if (fixed >= 0 && f.nt == 2 && f.nb > 1)
      f.bounds[1] = std::min(static_cast<std::size_t>(fixed), f.nb);  // 0 or nb: one thread idles
  }
  f.balance = fixed < 0 && f.nt > 1 ? balance : nullptr;
  if (f.n >= g_scatter_min.load(std::memory_order_relaxed)) {
    f.scatter.resize(f.nb);
    for (int t = 0; t < f.nt; ++t) {
      const std::size_t b0 = f.bounds[t], b1 = f.bounds[t + 1];
      for (std::size_t b = b0; b < b1; ++b)
        f.scatter[b] = block_min_owner_[b] >= static_cast<std::int64_t>(b0 * kBlock) ? 1 : 0;
    }
  } else {
    f.scatter.clear();
  }
  f.ahead = kick && params_.barostat == Barostat::none && f.nt > 1;
  if (f.ahead) {
    LeesEdwardsBox next = box_;
    next.advance_offset(params_.dt);  // the same operation as the next step's
    f.next = Drift{params_.dt, f.half, 1.0, 1.0, box_.rate * params_.dt, f.hly, next};
    for (auto* v : {&ahead_.x, &ahead_.y, &ahead_.vx, &ahead_.vy, &ahead_.refx, &ahead_.refy})
      v->resize(f.n);
    f.to = {ahead_.x.data(), ahead_.y.data(), ahead_.vx.data(), ahead_.vy.data(),
            ahead_.refx.data(), ahead_.refy.data()};
  }
}

// Called by every thread of the region. The pair pass of a thread's blocks, then its gather. The
// gather of particle i reads the pair forces of the entries naming i, owned by particles below
// i, and the pair pass of those owners reads i's position and velocity, which the gather's kick
// (and drift ahead) overwrites. So a block whose entries are all owned inside the thread's own
// range (block_min_owner_ >= the range's first particle) is gathered at once; the others (the
// rows next to the range below, and across the periodic y boundary, the rows named by the first
// rows) wait until every thread below has finished its pair pass. No thread waits for one above
// it, and thread 0 never waits. Each block is gathered in particle order and its sums are kept
// per block, so the order of the blocks changes no bit.
void Engine::run_forces(ForcePass& f, Team& team) {
  const std::size_t n = f.n;
  const int t = thread_id();
  const unsigned pass = team.begin_pass(t);
  const double t_start = f.balance ? seconds_now() : 0.0;
  const auto [b0, b1] = f.range(t, team_size());
  const int mode = f.mode + (f.stress ? 0 : 4);
  // scatter only in the split the flags were made for (not if OpenMP gave the region another
  // number of threads: then every block is gathered from its entries)
  const bool scattering = !f.scatter.empty() && team_size() == f.nt;
  ForceArgs a = f.a;
  a.scatter = f.scatter.data();
  auto pair_pass = [&](auto scattering) {  // std::bool_constant
    constexpr bool kS = decltype(scattering)::value;
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
      BlockSums& s = f.sums[b];
      static thread_local EntryBuffer buf;
      switch (mode) {
        case 0: force_range<0, true, kS>(a, i0, i1, s, buf); break;
        case 1: force_range<1, true, kS>(a, i0, i1, s, buf); break;
        case 2: force_range<2, true, kS>(a, i0, i1, s, buf); break;
        case 3: force_range<3, true, kS>(a, i0, i1, s, buf); break;
        case 4: force_range<0, false, kS>(a, i0, i1, s, buf); break;
        case 5: force_range<1, false, kS>(a, i0, i1, s, buf); break;
        case 6: force_range<2, false, kS>(a, i0, i1, s, buf); break;
        default: force_range<3, false, kS>(a, i0, i1, s, buf); break;
      }
    }
  };
  if (scattering) pair_pass(std::true_type{});
  else pair_pass(std::false_type{});
  team.mark_done(t, pass);
  // Newton's third law: subtract the pair forces of the entries naming i as partner, in entry
  // order (summed by the pair pass for a scatter block, else here from the reverse list); then
  // the second half kick (unit mass), the kinetic stress and, without a barostat,
  // the next step's half kick and drift. Everything the loop reads is copied into locals first:
  // through the shared ForcePass (or a closure's references) a store of a double might alias
  // them, and they would be reloaded for every particle.
  auto gather_block = [&](std::size_t b, auto summed, auto drift_ahead) {  // std::bool_constant each
    const double half = f.half, rate = f.rate, hly = f.hly;
    const bool kick = f.kick;
    const Drift next = f.next;
    const Drift::Arrays now = f.now, to = f.to;
    const double* __restrict pfx = pfx_.data();
    const double* __restrict pfy = pfy_.data();
    const std::int32_t *rs = rev_start_.data(), *rv = rev_.data();
    double* __restrict accx = accx_.data();
    double* __restrict accy = accy_.data();
    double *fx = p_.fx.data(), *fy = p_.fy.data(), *vx = p_.vx.data(), *vy = p_.vy.data();
    const double* y = p_.y.data();
    const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
    double kxx = 0, kxy = 0, kyy = 0;
    double move2 = 0.0, disp2 = 0.0;
    for (std::size_t i = i0; i < i1; ++i) {
      double gx = 0.0, gy = 0.0;
      if constexpr (decltype(summed)::value) {  // by the pair pass; left zero for the next
        gx = accx[i], gy = accy[i];
        accx[i] = 0.0, accy[i] = 0.0;
      } else {
        for (std::int32_t q = rs[i]; q < rs[i + 1]; ++q) {
          gx += pfx[rv[q]];
          gy += pfy[rv[q]];
        }
      }
      fx[i] -= gx;
      fy[i] -= gy;
      if (kick) {
        vx[i] += half * fx[i];
        vy[i] += half * fy[i];
      }
      const double cx = vx[i] - rate * (y[i] - hly), cy = vy[i];
      kxx += cx * cx;
      kxy += cx * cy;
      kyy += cy * cy;
    }
    if constexpr (decltype(drift_ahead)::value) drift_into(i0, i1, next, fx, fy, now, to, move2, disp2);
    BlockSums& s = f.sums[b];
    s.kxx = kxx, s.kxy = kxy, s.kyy = kyy, s.ke = 0.5 * (kxx + kyy);
    s.ahead_move2 = move2, s.ahead_disp2 = disp2;
  };
  const auto first = static_cast<std::int32_t>(b0 * kBlock);
  auto gather = [&](bool dependent) {  // the blocks owned in the range, or (after the wait) the others
    for (std::size_t b = b0; b < b1; ++b) {
      if ((block_min_owner_[b] < first) != dependent) continue;
      const bool summed = scattering && f.scatter[b] != 0;  // implies independent (the same split)
      if (f.ahead) {
        if (summed) gather_block(b, std::true_type{}, std::true_type{});
        else gather_block(b, std::false_type{}, std::true_type{});
      } else {
        if (summed) gather_block(b, std::true_type{}, std::false_type{});
        else gather_block(b, std::false_type{}, std::false_type{});
      }
    }
  };
  gather(false);
  if (f.balance) {
    const double t_wait = seconds_now();
    team.wait_done_below(t, pass);
    const double t_back = seconds_now();
    gather(true);
    f.balance->busy[t].busy += (seconds_now() - t_back) + (t_wait - t_start);
  } else {
    team.wait_done_below(t, pass);
    gather(true);
  }
}

void Engine::end_forces(const ForcePass& f) {
  BlockSums t;
  for (const auto& s : f.sums) {
    t.ixx += s.ixx, t.ixy += s.ixy, t.iyx += s.iyx, t.iyy += s.iyy;
    t.dxx += s.dxx, t.dxy += s.dxy, t.dyx += s.dyx, t.dyy += s.dyy;
    t.kxx += s.kxx, t.kxy += s.kxy, t.kyy += s.kyy, t.ke += s.ke;
    t.min_ratio2 = std::min(t.min_ratio2, s.min_ratio2);
    t.contacts += s.contacts;
    t.ahead_move2 = std::max(t.ahead_move2, s.ahead_move2);
    t.ahead_disp2 = std::max(t.ahead_disp2, s.ahead_disp2);
  }
  drifted_ahead_ = f.ahead;
  ahead_.max_move2 = t.ahead_move2, ahead_.max_disp2 = t.ahead_disp2;
  const double inv_a = 1.0 / box_.area();
  const double h = inv_a;  // each pair once (half list)
  if (f.stress) {
    obs_.interaction = {h * t.ixx, h * t.ixy, h * t.iyx, h * t.iyy};
    obs_.dissipative = {h * t.dxx, h * t.dxy, h * t.dyx, h * t.dyy};
    obs_.kinetic = {-inv_a * t.kxx, -inv_a * t.kxy, -inv_a * t.kxy, -inv_a * t.kyy};
  }
  obs_.kinetic_energy = t.ke;
  obs_.contacts = t.contacts;
  // a flagged contact (d < lim S): the exact smallest ratio (rare: the step is about to fail)
  obs_.min_distance_ratio = t.min_ratio2 < 1.0 ? smallest_distance_ratio() : 1.0;
}

void Engine::parallel_forces(ForcePass& f) {
  const int nt = f.nt;
  Team team(nt);
#pragma omp parallel num_threads(nt)
  run_forces(f, team);
}

void Engine::compute_forces_and_kick(bool kick, bool stress) {
  ForcePass f;
  begin_forces(f, kick, stress);
  parallel_forces(f);
  end_forces(f);
  if (stress) stress_step_ = step_;
}

// ---------------------------------------------------------------------------------------------
// One step in parts, so that run() can keep one parallel region over many steps:
// step_begin (serial): the cell update (barostat scaling from the stress at t, offset advance),
// the aging clock, the drift done ahead swapped in, the force pass's arguments; step_parallel
// (every thread of the team): the drift unless done ahead, then the force pass unless the move
// check fails or the list must be rebuilt; step_check (serial): the move check, true if the
// list must be rebuilt first (step_rebuild, outside a region: run() leaves its region for it);
// step_end (serial): the reduction and the checks. The operations, and so the bits, are those
// of one step() call each.
struct Engine::StepWork {
  ForcePass f;
  Drift drift;       // the drift in place (when not done ahead)
  bool drifted = false, stress = true;
  double clock_before = 0.0;
  double max_move2 = 0.0, max_disp2 = 0.0;
  bool forces_done = false;  // the force pass ran in step_parallel
  Balance balance;           // the split of the blocks between the threads, kept across steps
};

void Engine::StepWorkDeleter::operator()(StepWork* w) const { delete w; }

void Engine::step_begin(StepWork& w, bool need_stress) {
  const double dt = params_.dt, half = 0.5 * dt;
  w.stress = need_stress || params_.barostat != Barostat::none;

  double sx = 1.0, sy = 1.0;
  if (params_.barostat != Barostat::none) {
    if (stress_step_ != step_)
      throw core::Error("md: the barostat needs the stress of step " + std::to_string(step_) +
                        ", which was stepped without it (Engine::step(false) while the barostat was off)");
    const double p = params_.barostat == Barostat::normal ? obs_.p_yy()
                                                          : 0.5 * (obs_.p_xx() + obs_.p_yy());
    double rate_ln = (p - params_.pressure) / (params_.barostat_modulus * params_.barostat_tau);
    rate_ln = std::clamp(rate_ln * dt, -1e-3, 1e-3);
    sy = std::exp(rate_ln);
    if (params_.barostat == Barostat::isotropic) sx = sy;
    box_.ly *= sy;
    box_.lx *= sx;
    log_scale_since_build_ += std::abs(rate_ln) * (params_.barostat == Barostat::isotropic ? 2.0 : 1.0);
  }
  box_.advance_offset(dt);
  const double rdt = box_.rate * dt;
  strain_since_build_ += rdt;
  strain_ += rdt;
  const double hly = 0.5 * box_.ly;

  // The force pass of this step reads the aging clock at t + dt (restored if the step fails).
  w.clock_before = aging_clock_;
  if (!aging_.frozen) aging_clock_ += dt;

  // Half kick, drift, affine scaling, wrap; advect the reference points with the affine flow:
  // done by the last step's gather loop when drifted_ahead_ (no barostat, nothing changed
  // since), else by step_parallel.
  w.max_move2 = 0.0, w.max_disp2 = 0.0;
  w.drifted = drifted_ahead_;
  w.forces_done = false;
  if (w.drifted) {
    p_.x.swap(ahead_.x), p_.y.swap(ahead_.y), p_.vx.swap(ahead_.vx), p_.vy.swap(ahead_.vy);
    refx_.swap(ahead_.refx), refy_.swap(ahead_.refy);
    w.max_move2 = ahead_.max_move2, w.max_disp2 = ahead_.max_disp2;
    drifted_ahead_ = false;  // consumed (end_forces sets it again)
  }
  begin_forces(w.f, true, w.stress, &w.balance);  // after the swap: it points into the arrays
  w.drift = Drift{dt, half, sx, sy, rdt, hly, box_};
}

// Every thread of the team (or the caller alone, outside a region). All threads read the same
// maxima, so all take the same branch.
void Engine::step_parallel(StepWork& w, Team& team) {
  const double lim = params_.max_step_move;
  ForcePass& f = w.f;
  if (w.drifted) {
    if (w.max_move2 <= lim * lim && !needs_rebuild(w.max_disp2)) {
      run_forces(f, team);
      if (thread_id() == 0) w.forces_done = true;
    }
    return;
  }
  // Every per-particle loop runs over the same blocks with the same static schedule, so each
  // thread keeps working on the same particles (their data stay in its core's cache). The
  // maxima are kept per block and reduced by every thread after the barrier.
  const std::size_t n = f.n, nb = f.nb;
  {
    // thread-local copies: the shared originals are memory that the loop's stores of doubles
    // might alias, so their fields would be reloaded for every particle
    const Drift local = w.drift;
    const Drift::Arrays now = f.now;
    const double *fx = p_.fx.data(), *fy = p_.fy.data();
    const double t_start = f.balance ? seconds_now() : 0.0;
    const auto [b0, b1] = f.range(thread_id(), team_size());
    for (std::size_t b = b0; b < b1; ++b) {
      double move2 = 0.0, disp2 = 0.0;
      drift_in_place(b * kBlock, std::min(n, (b + 1) * kBlock), local, fx, fy, now, move2, disp2);
      f.sums[b].move2 = move2, f.sums[b].disp2 = disp2;
    }
    if (f.balance) f.balance->busy[thread_id()].busy += seconds_now() - t_start;
  }
  team.wait(team_size());
  double m = 0.0, d = 0.0;
  for (std::size_t b = 0; b < nb; ++b) m = std::max(m, f.sums[b].move2), d = std::max(d, f.sums[b].disp2);
  const bool go = m <= lim * lim && !needs_rebuild(d);
  if (go) run_forces(f, team);
  if (thread_id() == 0) w.max_move2 = m, w.max_disp2 = d, w.forces_done = go;
}

bool Engine::step_check(StepWork& w) {
  const double dt = params_.dt, lim = params_.max_step_move;
  if (!(w.max_move2 <= lim * lim)) {
    aging_clock_ = w.clock_before;
    throw InstabilityError(
        "md: unstable at step " + std::to_string(step_ + 1) + " (t = " + num(time_ + dt) + "): " +
        (std::isfinite(w.max_move2) ? "a particle moved " + num(std::sqrt(w.max_move2)) +
                                          " in one step (limit md.max_step_move = " + num(lim) + ")"
                                    : std::string("non-finite positions or velocities")) +
        ". " + advice());
  }
  return !w.forces_done;  // the list must be rebuilt before the force pass
}

void Engine::step_rebuild(StepWork& w) {
  build_list(true);
  begin_forces(w.f, true, w.stress, &w.balance);  // the arrays were permuted and reallocated
  parallel_forces(w.f);
}

void Engine::step_end(StepWork& w) {
  end_forces(w.f);
  if (w.f.balance) w.f.balance->rebalance();
  time_ += params_.dt;
  ++step_;
  if (w.stress) stress_step_ = step_;
  if (!std::isfinite(obs_.kinetic_energy) ||
      (w.stress && (!std::isfinite(obs_.interaction.xy) || !std::isfinite(obs_.interaction.yy))))
    throw InstabilityError("md: unstable at step " + std::to_string(step_) + " (t = " + num(time_) +
                           "): non-finite forces or velocities. " + advice());
  const double kinetic_per_disk = obs_.kinetic_energy / static_cast<double>(std::max<std::size_t>(1, p_.size()));
  if (kinetic_per_disk > params_.max_kinetic)
    throw InstabilityError("md: unstable at step " + std::to_string(step_) + " (t = " + num(time_) +
                           "): energy runaway, kinetic energy per disk " + num(kinetic_per_disk) +
                           " relative to the flow (limit md.max_kinetic = " + num(params_.max_kinetic) +
                           "). " + advice());
  if (params_.min_distance_ratio > 0.0 && obs_.min_distance_ratio < params_.min_distance_ratio)
    throw InstabilityError("md: unstable at step " + std::to_string(step_) + " (t = " + num(time_) +
                           "): two disks overlap to d/(R_i+R_j) = " + num(obs_.min_distance_ratio) +
                           " (limit md.min_distance_ratio = " + num(params_.min_distance_ratio) +
                           "). " + advice());
}

void Engine::step(bool need_stress) { run(1, need_stress); }

// k steps. On one thread each step's parts run in turn, with no parallel region at all. On a
// team, one parallel region holds the steps: thread 0 runs the serial parts, then starts the
// step's parallel part for the team; it waits for the others to finish it, and they wait for
// the next start (one spinning signal each way: Team::start, Team::finish). The region is left
// for a list rebuild (its loops are parallel regions of their own) or an error (rethrown here,
// the state as after the failing step).
void Engine::run(std::int64_t k, bool need_stress_last) {
  if (!work_) work_.reset(new StepWork);
  StepWork& w = *work_;
  std::int64_t done = 0;
  const auto need = [&](std::int64_t s) { return s == k - 1 && need_stress_last; };
  while (done < k) {
    const int nt = nthreads_for(p_.size());
    if (nt == 1) {
      Team solo(1);
      step_begin(w, need(done));
      step_parallel(w, solo);
      if (step_check(w)) step_rebuild(w);
      step_end(w);
      ++done;
      continue;
    }
    Team team(nt);
    std::exception_ptr error;
    bool stop = false, rebuild = false;
#pragma omp parallel num_threads(nt)
    {
      const int t = thread_id();
      const bool lead = t == 0;
      for (unsigned it = 1;; ++it) {
        if (lead) {
          if (!stop) {  // stop: set by the last step's end (a rebuild, an error)
            try {
              if (done == k) stop = true;
              else step_begin(w, need(done));
            } catch (...) {
              error = std::current_exception();
              stop = true;
            }
          }
          team.start(it);  // the step's arguments (or the stop) are visible to the team
        } else {
          team.await_start(it);
        }
        if (stop) break;
        step_parallel(w, team);
        if (!lead) {
          team.finish(t, it);
          continue;
        }
        team.await_finish(team_size(), it);  // the step's parallel work is done (the team
                                             // OpenMP gave, which may be smaller than nt)
        try {
          if (step_check(w)) {
            rebuild = stop = true;  // finished outside the region
          } else {
            step_end(w);
            ++done;
          }
        } catch (...) {
          error = std::current_exception();
          stop = true;
        }
      }
    }
    if (error) std::rethrow_exception(error);
    if (rebuild) {
      step_rebuild(w);
      step_end(w);
      ++done;
    }
  }
}

std::string Engine::advice() const {
  double rmin = 1e300;
  for (double r : p_.radius) rmin = std::min(rmin, r);
  double gmax = 0.0;
  if (params_.v0 > 0.0) {
    double amax = 0.0;
    for (double f : formed_)
      if (f != kOpen) amax = std::max(amax, aging_clock_ - f);
    gmax = std::max(aging_.value(amax), aging_.value(0.0));
  }
  const double est = stable_dt_estimate(params_, gmax, 2.0 * rmin);
  std::string s = "Likely cause: the time step dt = " + num(params_.dt);
  if (params_.dt > 0.5 * est)
    s += " is too large for the stiffest contact (estimate: stable below about " + num(est) +
         " with V0 = " + num(params_.v0) + ", alpha = " + num(params_.alpha) + ", G up to " +
         num(gmax) + "; the attractive zone's stiffness grows as G V0/(1-alpha)^2)";
  else
    s += " looks small enough (stable estimate " + num(est) +
         "); check the strain rate, the pressure, the starting configuration, or whether the attraction G V0 is strong enough to collapse the packing";
  return s + ". Reduce md.dt and resume from the last good checkpoint.";
}

// ---------------------------------------------------------------------------------------------
double Engine::smallest_distance_ratio() const {
  double m2 = 1.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::int32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
      const std::int32_t j = nbr_[k];
      double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
      box_.minimum_image(dx, dy);
      const double s = p_.radius[i] + p_.radius[j];
      m2 = std::min(m2, (dx * dx + dy * dy) / (s * s));
    }
  return std::sqrt(m2);
}

Analysis Engine::analyze(bool per_particle) const {
  Analysis r;
  const std::size_t n = p_.size();
  const SoftDiskElastic el;
  const AgingWell well{params_.v0, params_.alpha};
  std::vector<double> gsum(per_particle ? n : 0, 0.0);
  std::vector<int> gcnt(per_particle ? n : 0, 0);
  double sum_g = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r.kinetic_energy += 0.5 * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
    for (std::int32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
      if (formed_[k] == kOpen) continue;
      const std::int32_t j = nbr_[k];
      const double g = aging_.value(aging_clock_ - formed_[k]);
      if (per_particle) gsum[i] += g, gsum[j] += g, ++gcnt[i], ++gcnt[j];
      double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i];
      box_.minimum_image(dx, dy);
      const double d = std::sqrt(dx * dx + dy * dy), s = p_.radius[i] + p_.radius[j];
      r.potential_energy += el.evaluate(d, s).energy;
      r.min_distance_ratio = std::min(r.min_distance_ratio, d / s);
      if (params_.v0 > 0.0) r.potential_energy += g * well.evaluate(d, s).energy;
      sum_g += g;
      ++r.contacts;
    }
  }
  if (per_particle) {
    r.g_tot.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) r.g_tot[i] = gcnt[i] ? gsum[i] / gcnt[i] : 0.0;
  }
  r.mean_g = r.contacts ? sum_g / static_cast<double>(r.contacts) : 0.0;
  return r;
}

std::vector<Engine::Contact> Engine::contacts() const {
  std::vector<Contact> c;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::int32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k)
      if (formed_[k] != kOpen)
        c.push_back({std::min(p_.id[i], p_.id[nbr_[k]]), std::max(p_.id[i], p_.id[nbr_[k]]),
                     aging_clock_ - formed_[k]});
  std::sort(c.begin(), c.end(), [](const Contact& a, const Contact& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return c;
}

std::vector<std::pair<std::int32_t, std::int32_t>> Engine::list_pairs() const {
  std::vector<std::pair<std::int32_t, std::int32_t>> v;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::int32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k)
      v.emplace_back(static_cast<std::int32_t>(i), nbr_[k]);
  std::sort(v.begin(), v.end());
  return v;
}

void Engine::set_all_ages(double age) {
  for (auto& f : formed_)
    if (f != kOpen) f = aging_clock_ - age;
  compute_forces_and_kick(false);
}

double Engine::bytes_per_particle() const {
  const double n = static_cast<double>(std::max<std::size_t>(1, p_.size()));
  double b = 0;
  b += 9.0 * sizeof(double) * p_.x.capacity();  // x y vx vy fx fy radius refx refy
  for (const auto* v : {&ahead_.x, &ahead_.y, &ahead_.vx, &ahead_.vy, &ahead_.refx, &ahead_.refy})
    b += sizeof(double) * v->capacity();
  b += sizeof(std::int32_t) * p_.id.capacity() + p_.tracer.capacity();
  b += sizeof(std::int32_t) * (nbr_start_.capacity() + nbr_.capacity() + rev_start_.capacity() + rev_.capacity());
  b += sizeof(double) * (formed_.capacity() + pfx_.capacity() + pfy_.capacity() + accx_.capacity() + accy_.capacity());
  const ListScratch& w = scratch_;  // the rebuild's buffers, kept between rebuilds
  for (const auto* v : {&w.cell, &w.cell_start, &w.order, &w.inv, &w.fill, &w.members, &w.count,
                        &w.rows, &w.i32, &w.old_start, &w.old_nbr})
    b += sizeof(std::int32_t) * v->capacity();
  b += sizeof(double) * (w.old_formed.capacity() + w.dbl.capacity()) + w.u8.capacity();
  return b / n;
}

// ---------------------------------------------------------------------------------------------
// State serialization: plain little-endian PODs and length-prefixed arrays.
namespace {

template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::string& s, const std::vector<T>& v) {
  put<std::uint64_t>(s, v.size());
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
struct Reader {
  const std::string& s;
  std::size_t pos = 0;
  template <class T>
  T get() {
    if (pos + sizeof(T) > s.size()) throw core::Error("md: checkpoint state is truncated");
    T v;
    std::memcpy(&v, s.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T>
  void get_vec(std::vector<T>& v, std::uint64_t expect = ~0ull) {
    const auto n = get<std::uint64_t>();
    if ((expect != ~0ull && n != expect) || n > (s.size() - pos) / sizeof(T))
      throw core::Error("md: checkpoint state is inconsistent (array length)");
    v.resize(n);
    std::memcpy(v.data(), s.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

}  // namespace

// Params field by field (a raw struct would carry its 4 padding bytes, whose content is
// indeterminate, so equal states could give different files). The layout is the one of the
// former raw write (the barostat as int32 followed by 4 zero bytes), so older checkpoints load.
namespace {
void put_params(std::string& out, const Params& p) {
  for (double v : {p.dt, p.damping, p.v0, p.alpha, p.skin, p.drag}) put(out, v);
  put(out, static_cast<std::int32_t>(p.barostat));
  put(out, std::uint32_t{0});
  for (double v : {p.pressure, p.barostat_tau, p.barostat_modulus, p.max_step_move, p.min_distance_ratio})
    put(out, v);
}
Params get_params(Reader& r) {
  Params p;
  for (double* v : {&p.dt, &p.damping, &p.v0, &p.alpha, &p.skin, &p.drag}) *v = r.get<double>();
  const auto b = r.get<std::int32_t>();
  r.get<std::uint32_t>();  // padding of the former raw layout (any value)
  if (b < 0 || b > static_cast<std::int32_t>(Barostat::isotropic))
    throw core::Error("md: checkpoint state is inconsistent (barostat " + std::to_string(b) + ")");
  p.barostat = static_cast<Barostat>(b);
  for (double* v : {&p.pressure, &p.barostat_tau, &p.barostat_modulus, &p.max_step_move, &p.min_distance_ratio})
    *v = r.get<double>();
  return p;
}
// max_kinetic is not in the state (a newer key; a resumed run takes it from its configuration).
static_assert(sizeof(Params) == 13 * sizeof(double), "Params changed: update put_params / get_params");
static_assert(sizeof(LeesEdwardsBox) == 4 * sizeof(double) && sizeof(StepObservables) == 15 * sizeof(double),
              "a raw-written state struct has padding or changed: write it field by field");
}  // namespace

void Engine::save_state(std::string& out) const {
  out.clear();
  put_params(out, params_);
  put(out, box_);
  put(out, time_), put(out, step_), put(out, strain_);
  put(out, strain_since_build_), put(out, log_scale_since_build_), put(out, list_cutoff_max_);
  put(out, rebuilds_);
  put(out, aging_clock_);
  put(out, obs_);
  put_vec(out, p_.x), put_vec(out, p_.y), put_vec(out, p_.vx), put_vec(out, p_.vy);
  put_vec(out, p_.fx), put_vec(out, p_.fy), put_vec(out, p_.radius), put_vec(out, p_.id);
  put_vec(out, p_.tracer);
  put_vec(out, refx_), put_vec(out, refy_);
  put_vec(out, nbr_start_), put_vec(out, nbr_), put_vec(out, formed_);
}

Engine Engine::load_state(const std::string& in, const aging::Aging& aging) {
  Engine e;
  e.aging_ = aging;
  Reader r{in};
  e.params_ = get_params(r);
  e.box_ = r.get<LeesEdwardsBox>();
  e.time_ = r.get<double>(), e.step_ = r.get<std::int64_t>(), e.strain_ = r.get<double>();
  e.strain_since_build_ = r.get<double>(), e.log_scale_since_build_ = r.get<double>();
  e.list_cutoff_max_ = r.get<double>();
  e.rebuilds_ = r.get<std::int64_t>();
  e.aging_clock_ = r.get<double>();
  e.obs_ = r.get<StepObservables>();
  r.get_vec(e.p_.x);
  const std::uint64_t n = e.p_.x.size();
  r.get_vec(e.p_.y, n), r.get_vec(e.p_.vx, n), r.get_vec(e.p_.vy, n), r.get_vec(e.p_.fx, n);
  r.get_vec(e.p_.fy, n), r.get_vec(e.p_.radius, n), r.get_vec(e.p_.id, n), r.get_vec(e.p_.tracer, n);
  r.get_vec(e.refx_, n), r.get_vec(e.refy_, n);
  r.get_vec(e.nbr_start_, n + 1), r.get_vec(e.nbr_), r.get_vec(e.formed_);
  if (r.pos != in.size()) throw core::Error("md: checkpoint state has trailing bytes");
  if (e.nbr_.size() != e.formed_.size() || e.nbr_start_.empty() ||
      static_cast<std::size_t>(e.nbr_start_.back()) != e.nbr_.size())
    throw core::Error("md: checkpoint state is inconsistent (neighbour list)");
  for (auto j : e.nbr_)
    if (j < 0 || static_cast<std::uint64_t>(j) >= n)
      throw core::Error("md: checkpoint state is inconsistent (neighbour index)");
  e.build_reverse();
  e.stress_step_ = e.step_;  // a saved state carries the stress of its step
#ifdef _OPENMP
  omp_set_dynamic(0);
#endif
  e.params_.validate("checkpoint md.");
  return e;
}

}  // namespace md
