// md/src/analysis.cpp -- observables computed on demand from the state; memory use.
#include <algorithm>
#include <cmath>

#include "md/src/internal.hpp"

namespace md {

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

}  // namespace md
