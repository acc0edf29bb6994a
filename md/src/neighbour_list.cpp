// md/src/neighbour_list.cpp -- the cell list, the half Verlet list with its contact clocks
// carried across rebuilds, the reverse list of the gather.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "md/src/internal.hpp"

namespace md {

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
  const int nt = nthreads_for(n, max_threads_);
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

// The list is rebuilt a little before the skin is used up (2 % of it): the displacement bound is
// evaluated after the step's drift, so the pair that would next enter the cutoff is still found.
constexpr double kRebuildMargin = 0.98;

bool Engine::needs_rebuild(double max_disp2) const {
  const double affine = (std::abs(strain_since_build_) + log_scale_since_build_) * list_cutoff_max_;
  return 2.0 * std::sqrt(max_disp2) + affine >= kRebuildMargin * params_.skin;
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

}  // namespace md
