// md/src/force_pass.cpp -- the force pass: pair pass, Newton's-third-law gather, second half
// kick, kinetic stress, the block-ordered reduction.
#include <cmath>
#include <type_traits>

#include "md/fast_log.hpp"
#include "md/src/force_pass.hpp"
#include "md/src/internal.hpp"
#include "md/src/kernel.hpp"
#include "md/src/team.hpp"

namespace md {

// Fills f, reusing its buffers (no allocation on a step once they have grown).
void Engine::begin_forces(ForcePass& f, bool kick, bool stress, Balance* balance) {
  f.n = p_.size();
  f.nb = (f.n + kBlock - 1) / kBlock;
  f.sums.assign(f.nb, BlockSums{});
  f.a = ForceArgs{.x = p_.x.data(), .y = p_.y.data(), .vx = p_.vx.data(), .vy = p_.vy.data(),
                  .r = p_.radius.data(), .fx = p_.fx.data(), .fy = p_.fy.data(),
                  .start = nbr_start_.data(), .nbr = nbr_.data(), .formed = formed_.data(),
                  .pfx = pfx_.data(), .pfy = pfy_.data(), .accx = accx_.data(), .accy = accy_.data(),
                  .scatter = nullptr, .box = box_, .c = params_.damping, .drag = params_.drag,
                  .v0 = params_.v0, .alpha = params_.alpha, .clock = aging_clock_, .aging = &aging_,
                  .g_const = 0.0, .log_law = aging::Logarithmic{}, .log_tau0 = 0.0,
                  .lim2 = params_.min_distance_ratio * params_.min_distance_ratio};
  f.term = AgingTerm::law;
  if (params_.v0 == 0.0) {
    f.term = AgingTerm::none;
  } else if (aging_.is_constant()) {
    f.a.g_const = aging_.value(0.0);
    f.term = f.a.g_const == 0.0 ? AgingTerm::none : AgingTerm::constant;
  } else if (const auto* l = std::get_if<aging::Logarithmic>(&aging_.law)) {
    f.a.log_law = *l, f.a.log_tau0 = fast_log(l->tau0);  // so that G(0) = g0 exactly
    f.term = AgingTerm::logarithmic;
  }
  f.half = 0.5 * params_.dt;
  f.rate = box_.rate, f.hly = 0.5 * box_.ly;
  f.kick = kick, f.stress = stress;
  f.now = {p_.x.data(), p_.y.data(), p_.vx.data(), p_.vy.data(), refx_.data(), refy_.data()};
  // With a barostat the next step's scaling needs this step's full stress (the kinetic part
  // included), known only after the gather: that step drifts on its own. The drift ahead saves
  // a barrier but writes six more arrays: on one thread (no barrier to save) it lost 4 %.
  f.nt = nthreads_for(f.n, max_threads_);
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
  const int t = team.thread();
  const unsigned pass = team.begin_pass(t);
  const double t_start = f.balance ? seconds_now() : 0.0;
  const auto [b0, b1] = f.range(t, team.size());
  // scatter only in the split the flags were made for (not if OpenMP gave the region another
  // number of threads: then every block is gathered from its entries)
  const bool scattering = !f.scatter.empty() && team.size() == f.nt;
  ForceArgs a = f.a;
  a.scatter = f.scatter.data();
  const ForceRangeFn pair_pass = force_range_for(f.term, f.stress, scattering);
  for (std::size_t b = b0; b < b1; ++b) {
    static thread_local EntryBuffer buf;
    pair_pass(a, b * kBlock, std::min(n, b * kBlock + kBlock), f.sums[b], buf);
  }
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
      const double cx = vx[i] - LeesEdwardsBox::flow_at(rate, y[i], hly), cy = vy[i];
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

}  // namespace md
