// md/src/ratemap.cpp -- see md/ratemap.hpp.
#include "md/ratemap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/validate.hpp"

namespace md {

void RateMapSpec::validate() const {
  core::require(bins_x >= 2, "ratemap.bins_x", double(bins_x), "must be >= 2");
  core::require(bins_y >= 2, "ratemap.bins_y", double(bins_y), "must be >= 2");
  if (windows.empty()) throw core::Error("ratemap.windows is empty: give at least one strain window");
  for (double w : windows)
    core::require(std::isfinite(w) && w > 0.0, "ratemap.windows", w, "every window must be > 0");
  core::require(std::isfinite(skip_strain) && skip_strain >= 0.0, "ratemap.skip_strain", skip_strain, "must be >= 0");
  core::require(band_threshold > 0.0, "ratemap.band_threshold", band_threshold, "must be > 0");
}

BinnedSnapshot bin_state(const Particles& p, const LeesEdwardsBox& box, std::int64_t step, double time,
                         double strain, int nx, int ny) {
  BinnedSnapshot b;
  b.step = step, b.time = time, b.strain = strain, b.rate = box.rate;
  b.lx = box.lx, b.ly = box.ly, b.nx = nx, b.ny = ny;
  const std::size_t cells = std::size_t(nx) * std::size_t(ny);
  b.sum_vx.assign(cells, 0.0);
  b.count.assign(cells, 0.0);
  double diameter = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = p.x[i], y = p.y[i], vx = p.vx[i], sx = 0.0, sy = 0.0;
    box.wrap(x, y, vx, sx, sy);  // a sheared image: wrapped position, v_x with the jump
    const int ix = std::min(nx - 1, static_cast<int>(x / b.lx * double(nx)));
    const int iy = std::min(ny - 1, static_cast<int>(y / b.ly * double(ny)));
    const std::size_t c = std::size_t(ix) + std::size_t(nx) * std::size_t(iy);
    b.sum_vx[c] += vx;
    b.count[c] += 1.0;
    diameter += 2.0 * p.radius[i];
  }
  b.mean_diameter = p.size() ? diameter / double(p.size()) : 0.0;
  return b;
}

BinnedSnapshot bin_snapshot(const Snapshot& s, int nx, int ny) {
  return bin_state(s.particles, s.box, s.step, s.time, s.strain, nx, ny);
}

std::vector<std::filesystem::path> snapshot_files(const std::filesystem::path& dir) {
  std::vector<std::pair<long long, std::filesystem::path>> found;
  if (!std::filesystem::is_directory(dir)) throw core::Error("--in " + dir.string() + ": not a folder");
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("snap_", 0) != 0 || e.path().extension() != ".xyz") continue;
    try {
      found.emplace_back(std::stoll(name.substr(5)), e.path());
    } catch (...) {
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<std::filesystem::path> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

namespace {
std::string str(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
}  // namespace

std::size_t window_first(const std::vector<BinnedSnapshot>& snaps, double window) {
  if (snaps.size() < 2)
    throw core::Error("ratemap.windows = " + str(window) + ": the run has " + std::to_string(snaps.size()) +
                      " snapshot(s); a window needs at least 2 (shear with md.snapshot_every > 0)");
  const double end = snaps.back().strain, span = end - snaps.front().strain;
  const double tol = 1e-9 * std::max(1.0, std::abs(end));
  if (window > span + tol)
    throw core::Error("ratemap.windows = " + str(window) + " is longer than the snapshots span (strain " +
                      str(snaps.front().strain) + " to " + str(end) + ", " + str(span) + ")");
  std::size_t first = snaps.size() - 1;
  while (first > 0 && snaps[first - 1].strain >= end - window - tol) --first;
  if (snaps.size() - first < 2)
    throw core::Error("ratemap.windows = " + str(window) + " holds fewer than 2 snapshots (they are " +
                      str(span / double(snaps.size() - 1)) + " of strain apart); take a longer window or a smaller md.snapshot_every");
  return first;
}

RateMap rate_map(const std::vector<BinnedSnapshot>& snaps, std::size_t first, double window) {
  RateMap m;
  const BinnedSnapshot& last = snaps.back();
  m.window = window, m.first = first, m.count = snaps.size() - first;
  m.strain_start = snaps[first].strain, m.strain_end = last.strain;
  m.step_start = snaps[first].step, m.step_end = last.step;
  m.nx = last.nx, m.ny = last.ny, m.lx = last.lx;
  const std::size_t nx = std::size_t(m.nx), ny = std::size_t(m.ny);
  std::vector<double> s(nx * ny, 0.0), c(nx * ny, 0.0);
  double rate = 0.0;
  for (std::size_t k = first; k < snaps.size(); ++k) {
    for (std::size_t j = 0; j < s.size(); ++j) s[j] += snaps[k].sum_vx[j], c[j] += snaps[k].count[j];
    m.ly += snaps[k].ly / double(m.count);
    rate += snaps[k].rate / double(m.count);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.rate.assign(nx * ny, nan);
  std::vector<double> u(ny);
  for (std::size_t ix = 0; ix < nx; ++ix) {
    for (std::size_t iy = 0; iy < ny; ++iy) {
      const std::size_t j = ix + nx * iy;
      u[iy] = c[j] > 0.0 ? s[j] / c[j] : nan;  // NaN propagates to the rates beside an empty cell
    }
    const std::vector<double> r = local_rates(u, rate, m.ly);  // the boundary row with the jump
    for (std::size_t iy = 0; iy < ny; ++iy) m.rate[ix + nx * iy] = r[iy];
  }
  std::vector<double> ok;
  for (double r : m.rate)
    if (std::isfinite(r)) ok.push_back(r);
  m.empty = m.rate.size() - ok.size();
  if (!ok.empty()) {
    double s1 = 0.0, s2 = 0.0;
    for (double r : ok) s1 += r, s2 += r * r;
    m.mean_rate = s1 / double(ok.size());
    const double var = std::max(0.0, s2 / double(ok.size()) - m.mean_rate * m.mean_rate);
    m.cv = m.mean_rate != 0.0 ? std::sqrt(var) / std::abs(m.mean_rate) : 0.0;
    m.uniformity = band_measures(ok, rate, m.ly, 0.5, 1.0).share;  // the participation, as band_share
  }
  return m;
}

RateProfile rate_profile(const std::vector<BinnedSnapshot>& snaps, double skip_strain, double threshold) {
  RateProfile p;
  std::size_t first = 0;
  while (first < snaps.size() && snaps[first].strain < skip_strain) ++first;
  if (first == snaps.size())
    throw core::Error("ratemap.skip_strain = " + str(skip_strain) + " leaves no snapshot (the last is at strain " +
                      (snaps.empty() ? std::string("-") : str(snaps.back().strain)) + ")");
  p.first = first, p.count = snaps.size() - first;
  const std::size_t nx = std::size_t(snaps.back().nx), ny = std::size_t(snaps.back().ny);
  std::vector<double> s(ny, 0.0), c(ny, 0.0);
  double rate = 0.0, diameter = 0.0;
  for (std::size_t k = first; k < snaps.size(); ++k) {
    for (std::size_t iy = 0; iy < ny; ++iy)
      for (std::size_t ix = 0; ix < nx; ++ix) s[iy] += snaps[k].sum_vx[ix + nx * iy], c[iy] += snaps[k].count[ix + nx * iy];
    p.ly += snaps[k].ly / double(p.count);
    rate += snaps[k].rate / double(p.count);
    diameter += snaps[k].mean_diameter / double(p.count);
  }
  p.u.assign(ny, 0.0);
  for (std::size_t iy = 0; iy < ny; ++iy) p.u[iy] = c[iy] > 0.0 ? s[iy] / c[iy] : 0.0;
  p.local = local_rates(p.u, rate, p.ly);
  p.band = band_measures(p.local, rate, p.ly, threshold, diameter);
  return p;
}

std::vector<std::uint8_t> sliding_rows(const std::vector<double>& local, double rate, double threshold) {
  std::vector<std::uint8_t> m(local.size(), 0);
  for (std::size_t k = 0; k < local.size(); ++k) m[k] = local[k] > threshold * rate ? 1 : 0;
  return m;
}

std::vector<std::uint8_t> band_core(const std::vector<double>& local, double rate, double threshold) {
  const std::vector<std::uint8_t> slide = sliding_rows(local, rate, threshold);
  const std::size_t n = local.size();
  std::vector<std::uint8_t> core(n, 0);
  if (n == 0) return core;
  const std::size_t top = std::size_t(std::max_element(local.begin(), local.end()) - local.begin());
  if (!slide[top]) return core;
  core[top] = 1;
  for (std::size_t k = (top + 1) % n; slide[k] && !core[k]; k = (k + 1) % n) core[k] = 1;
  for (std::size_t k = (top + n - 1) % n; slide[k] && !core[k]; k = (k + n - 1) % n) core[k] = 1;
  return core;
}

BandAge band_age(const Snapshot& s, const std::vector<std::uint8_t>& rows) {
  BandAge a;
  const Particles& p = s.particles;
  const std::size_t n = rows.size();
  a.in_band.assign(p.size(), 0);
  double sum_in = 0.0, sum_out = 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n == 0 || s.g_tot.size() != p.size()) {
    a.g_inside = a.g_outside = a.ratio = nan;
    return a;
  }
  const double h = s.box.ly / double(n);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = p.x[i], y = p.y[i], vx = p.vx[i], sx = 0.0, sy = 0.0;
    s.box.wrap(x, y, vx, sx, sy);
    const long long face = std::llround(y / h) - 1;  // the nearest row boundary, periodic
    const std::size_t k = std::size_t(((face % (long long)n) + (long long)n) % (long long)n);
    if (rows[k]) {
      a.in_band[i] = 1;
      ++a.inside;
      sum_in += s.g_tot[i];
    } else {
      ++a.outside;
      sum_out += s.g_tot[i];
    }
  }
  a.g_inside = a.inside ? sum_in / double(a.inside) : nan;
  a.g_outside = a.outside ? sum_out / double(a.outside) : nan;
  a.ratio = (a.inside && a.outside && a.g_outside != 0.0) ? a.g_inside / a.g_outside : nan;
  return a;
}

void write_rate_map(const std::filesystem::path& path, const RateMap& m, double gdot) {
  core::CsvWriter c(path, {"ix", "iy", "x", "y", "rate", "rate_over_gdot"});
  for (int iy = 0; iy < m.ny; ++iy)
    for (int ix = 0; ix < m.nx; ++ix) {
      const double r = m.rate[std::size_t(ix) + std::size_t(m.nx) * std::size_t(iy)];
      c.row({double(ix), double(iy), (ix + 0.5) * m.lx / m.nx, (iy + 1.0) * m.ly / m.ny, r,
             gdot != 0.0 ? r / gdot : std::nan("")});
    }
  c.commit();
}

LiveRateMaps::LiveRateMaps(int nx, int ny, double window, std::function<void(const RateMap&)> done)
    : nx_(nx), ny_(ny), window_(window), done_(std::move(done)) {}

void LiveRateMaps::sample(const Engine& e, const Analysis&) {
  snaps_.push_back(bin_state(e.particles(), e.box(), e.step_count(), e.time(), e.strain(), nx_, ny_));
  const double span = snaps_.back().strain - snaps_.front().strain;
  if (snaps_.size() < 2 || span < window_ - 1e-9 * std::max(1.0, std::abs(snaps_.back().strain))) return;
  done_(rate_map(snaps_, 0, span));
  BinnedSnapshot keep = std::move(snaps_.back());
  snaps_.clear();
  snaps_.push_back(std::move(keep));
}

}  // namespace md
