// compare/src/curves.cpp -- flow curves read from the files the tiers write; interpolation, dsigma.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <nlohmann/json.hpp>

#include "compare/compare.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace compare {

std::string tier_name(Tier t) {
  switch (t) {
    case Tier::pt: return "pt";
    case Tier::stack: return "stack";
    case Tier::md: return "md";
    case Tier::file: break;
  }
  return "file";
}

namespace {

const char* kColumns = "rate,sigma_mean,sigma_std,sigma_sem";

// Column `name` of the table, or an error naming the file and the column.
std::vector<double> column(const core::CsvTable& t, const fs::path& file, const std::string& name) {
  if (std::find(t.columns.begin(), t.columns.end(), name) == t.columns.end())
    throw core::Error(file.string() + ": no column '" + name + "': not a flow curve (it needs " + kColumns + ")");
  return t.values(name);
}

bool has_column(const core::CsvTable& t, const std::string& name) {
  return std::find(t.columns.begin(), t.columns.end(), name) != t.columns.end();
}

// Every value finite (and >= lo, or > 0 when positive); the error names file, line and column.
void check_values(const std::vector<double>& v, const fs::path& file, const std::string& name, bool positive) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = file.string() + ":" + std::to_string(i + 2) + ": column '" + name + "'";
    if (!std::isfinite(v[i])) throw core::Error(where + " is not a finite number");
    if (positive ? !(v[i] > 0) : !(v[i] >= 0))
      throw core::Error(where + (positive ? " must be > 0" : " must be >= 0"));
  }
}

struct RunJson {
  bool found = false;
  std::string tool;
  nlohmann::json params;
};

RunJson read_run_json(const fs::path& dir) {
  RunJson r;
  const fs::path p = dir / "run.json";
  std::ifstream in(p);
  if (!in) return r;
  try {
    const auto j = nlohmann::json::parse(in);
    r.tool = j.value("tool", std::string());
    if (j.contains("parameters")) r.params = j["parameters"];
    r.found = true;
  } catch (const std::exception& e) {
    throw core::Error(p.string() + ": not a readable run.json (" + e.what() + ")");
  }
  return r;
}

Tier tier_of(const RunJson& r, const fs::path& dir) {
  if (!r.found) return Tier::file;
  if (r.tool == "pt flowcurve") return Tier::pt;
  if (r.tool == "stack flowcurve") return Tier::stack;
  if (r.tool == "md flowcurve") return Tier::md;
  throw core::Error((dir / "run.json").string() + ": tool '" + r.tool +
                    "' writes no flow curve (compare reads pt flowcurve, stack flowcurve, md flowcurve)");
}

// A dotted key of run.json's parameters ("stack.layers"), or null.
const nlohmann::json* param(const RunJson& r, const std::string& section, const std::string& key) {
  if (!r.params.is_object() || !r.params.contains(section)) return nullptr;
  const auto& s = r.params[section];
  if (!s.is_object() || !s.contains(key)) return nullptr;
  return &s[key];
}

void sort_by_rate(FlowCurve& c) {
  std::vector<std::size_t> o(c.size());
  std::iota(o.begin(), o.end(), 0);
  std::sort(o.begin(), o.end(), [&](auto a, auto b) { return c.rate[a] < c.rate[b]; });
  auto perm = [&](std::vector<double>& v) {
    if (v.empty()) return;
    std::vector<double> w(v.size());
    for (std::size_t i = 0; i < o.size(); ++i) w[i] = v[o[i]];
    v = std::move(w);
  };
  perm(c.rate), perm(c.sigma), perm(c.std), perm(c.sem), perm(c.share), perm(c.band_rate), perm(c.drop_max);
}

}  // namespace

FlowCurve read_curve_file(const fs::path& csv, Tier tier, bool aging) {
  std::error_code ec;
  if (!fs::is_regular_file(csv, ec)) throw core::Error(csv.string() + ": no such flow-curve file");
  const auto t = core::read_csv(csv);
  FlowCurve c;
  c.file = csv;
  c.tier = tier;
  c.aging = aging;
  c.rate = column(t, csv, "rate");
  c.sigma = column(t, csv, "sigma_mean");
  c.std = column(t, csv, "sigma_std");
  c.sem = column(t, csv, "sigma_sem");
  if (c.size() < 2)
    throw core::Error(csv.string() + ": " + std::to_string(c.size()) +
                      (c.size() == 1 ? " rate only" : " rates") + ": a flow curve needs at least 2 (column 'rate')");
  check_values(c.rate, csv, "rate", true);
  check_values(c.sigma, csv, "sigma_mean", false);
  check_values(c.std, csv, "sigma_std", false);
  check_values(c.sem, csv, "sigma_sem", false);
  for (std::size_t i = 0; i + 1 < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if (c.rate[i] == c.rate[j])
        throw core::Error(csv.string() + ": column 'rate' has the rate " + core::format_double(c.rate[i]) + " twice");
  if (has_column(t, "band_share")) {  // md
    c.share = t.values("band_share");
    check_values(c.share, csv, "band_share", false);
    if (has_column(t, "band_rate")) c.band_rate = t.values("band_rate");
    if (has_column(t, "band_width")) {
      const auto w = t.values("band_width");
      for (std::size_t i = 0; i < w.size(); ++i)
        if (c.share[i] > 0 && std::isfinite(w[i]) && w[i] > 0) c.system_size = std::max(c.system_size, w[i] / c.share[i]);
    }
  }
  sort_by_rate(c);
  return c;
}

std::vector<FlowCurve> load(const fs::path& in) {
  std::error_code ec;
  const bool dir = fs::is_directory(in, ec);
  if (!dir && !fs::is_regular_file(in, ec)) throw core::Error(in.string() + ": no such run folder or flow-curve file");
  const fs::path folder = dir ? in : in.parent_path().empty() ? fs::path(".") : in.parent_path();
  const RunJson rj = read_run_json(folder);
  const Tier tier = tier_of(rj, folder);
  const auto* kind = param(rj, "aging", "kind");
  const bool aged_kind = !(kind && kind->is_string() && kind->get<std::string>() == "none");
  std::vector<fs::path> files;
  if (dir) {
    if (!fs::is_regular_file(in / "flowcurve.csv", ec))
      throw core::Error(in.string() + ": no flowcurve.csv in this folder (a run of pt, stack or md flowcurve)");
    files.push_back(in / "flowcurve.csv");
    if (fs::is_regular_file(in / "flowcurve_noaging.csv", ec)) files.push_back(in / "flowcurve_noaging.csv");
  } else {
    files.push_back(in);
  }
  std::string element;  // the PT element of a pt or stack run
  if (tier == Tier::pt || tier == Tier::stack) {
    const std::string sec = tier == Tier::pt ? "pt" : "stack";
    const auto *k0 = param(rj, sec, "k0"), *lo = param(rj, sec, "delta_min"), *hi = param(rj, sec, "delta_max"),
               *ls = param(rj, sec, "landscape");
    if (k0 && lo && hi && k0->is_number() && lo->is_number() && hi->is_number())
      element = "k0=" + core::format_double(k0->get<double>()) + " delta=" + core::format_double(lo->get<double>()) + ".." +
                core::format_double(hi->get<double>()) + (ls && ls->is_string() ? " " + ls->get<std::string>() : "");
  }
  std::vector<FlowCurve> out;
  for (const auto& f : files) {
    const bool noaging = f.filename() == "flowcurve_noaging.csv";
    FlowCurve c = read_curve_file(f, tier, noaging ? false : aged_kind);
    c.label = tier_name(tier) + (c.aging ? "" : " noaging");
    c.element = element;
    if (tier == Tier::pt && c.aging && f.filename() == "flowcurve.csv" &&
        fs::is_regular_file(folder / "minimum.csv", ec)) {  // the rates added around the minimum
      const auto m = read_curve_file(folder / "minimum.csv", tier, true);
      for (std::size_t i = 0; i < m.size(); ++i)
        if (std::find(c.rate.begin(), c.rate.end(), m.rate[i]) == c.rate.end()) {
          c.rate.push_back(m.rate[i]), c.sigma.push_back(m.sigma[i]);
          c.std.push_back(m.std[i]), c.sem.push_back(m.sem[i]);
        }
    }
    if (tier == Tier::stack && c.aging) {  // band share = sliding layers / N
      const auto t = core::read_csv(f);
      const std::string col = has_column(t, "window_sliding") ? "window_sliding" : "band_width";
      const auto* layers = param(rj, "stack", "layers");
      if (has_column(t, col) && layers && layers->is_number() && layers->get<double>() > 0) {
        c.system_size = layers->get<double>();
        c.share = t.values(col);
        check_values(c.share, f, col, false);
        for (auto& s : c.share) s /= c.system_size;
        if (has_column(t, "window_rate")) c.band_rate = t.values("window_rate");
        if (has_column(t, "drop_max")) c.drop_max = t.values("drop_max");  // the stack's stick-slip test
      }
    }
    sort_by_rate(c);
    out.push_back(std::move(c));
  }
  return out;
}

double sigma_at(const FlowCurve& c, double rate, double* sem) {
  const std::size_t n = c.size();
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::log10(c.rate[i]);
  const double q = std::clamp(std::log10(rate), x.front(), x.back());
  const gsl_interp_type* type = n >= 3 ? gsl_interp_steffen : gsl_interp_linear;
  auto eval = [&](const std::vector<double>& y) {
    gsl_interp* it = gsl_interp_alloc(type, n);
    gsl_interp_accel* acc = gsl_interp_accel_alloc();
    gsl_interp_init(it, x.data(), y.data(), n);
    double v = 0.0;
    gsl_interp_eval_e(it, x.data(), y.data(), q, acc, &v);
    gsl_interp_accel_free(acc);
    gsl_interp_free(it);
    return v;
  };
  if (sem) {  // linear in log rate between the two points around q
    std::size_t k = 0;
    while (k + 2 < n && x[k + 1] < q) ++k;
    const double f = (q - x[k]) / (x[k + 1] - x[k]);
    *sem = (1 - f) * c.sem[k] + f * c.sem[k + 1];
  }
  return eval(c.sigma);
}

Fluctuation fluctuation(const FlowCurve& c) {
  Fluctuation f;
  const std::size_t n = c.size();
  f.low = {c.std.front(), c.sem.front() / std::sqrt(2.0)};
  f.high = {c.std[n - 1], c.sem[n - 1] / std::sqrt(2.0)};
  if (f.high.v > 0) {
    f.ratio.v = f.low.v / f.high.v;
    f.ratio.err = f.ratio.v * std::hypot(f.low.v > 0 ? f.low.err / f.low.v : 0.0, f.high.err / f.high.v);
  }
  return f;
}

}  // namespace compare
