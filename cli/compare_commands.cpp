// cli/compare_commands.cpp -- `agingshear compare RUN_OR_FILE...`: the flow curves of any tiers read
// back, read off (Herschel-Bulkley, minimum, negative slope, dsigma), mapped onto a reference's
// units, the lever rule from the mean field against the measured bands; report.md, CSV, PNG.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "cli/commands.hpp"
#include "compare/compare.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/validate.hpp"

namespace fs = std::filesystem;
namespace cmp = compare;

namespace cli {
namespace {

std::string compare_defaults() {
  return R"([compare]
# agingshear compare RUN_OR_FILE...: flow curves of pt, stack and md flowcurve runs (folders or CSV files)
reference = "auto"        # the units of the chart and the report: auto (md if given, else the first input), or an input's label (pt, stack, md, md-2, file, ...)
map_on = "aging"          # the curves the map used is fitted on, matched by aging: aging, noaging or both (those present; all there are when none of these)
map_share_min = 0.0       # only reference points whose band share is at least this enter the map (uniform flow: 0.9); 0 = all, in [0, 1]
map_scan_decades = 4.0    # log10 c scanned in [-d, d] for the map's start, in (0, 12]
map_scan_points = 161     # points of that scan, in [3, 1e5]
map_min_points = 3        # reference points inside the mapped curve's rates at least, in [3, 1000]
bootstrap = 200           # refits over curves redrawn within their sem (errors of the fits and the minimum), in [0, 1e5]
hb_rate_max = 0.1         # the Herschel-Bulkley fit uses the no-aging points up to this rate (in the curve's own units; pt.fit_rate_max is 0.1 too); 0 = all, >= 0
stick_slip_ratio = 0.1    # a point with dsigma >= this * sigma stick-slips (not a band point; the stack uses its drop_max), > 0
lever_sigma_0 = "measured"  # the plateau of the mean-field lever rule: measured (the banded tier's band points) or minimum (the mean-field curve's minimum)
tolerance = 2.0           # a value agrees when within this many combined errors, > 0
lever_tolerance = 0.25    # the lever rule holds when the mean |predicted - measured| width is at most this share of the measured, > 0
# Fitting the mean field to the reference's aging curve (seconds of PT for hours of MD): GSL Nelder-Mead over
# (k0, gmax, tau, spread) of exp_saturation PT, wells uniform in [1 - spread, 1 + spread], each curve mapped by the map above
fit_pt = false            # run the fit (about 100 PT flow curves: tens of seconds)
fit_k0 = 0.3              # the start: spring constant, > 0
fit_gmax = 4.0            # the start: gmax, > 1
fit_tau = 10.0            # the start: tau, > 0
fit_spread = 0.5          # the start: well widths uniform in [1 - spread, 1 + spread] (the paper's [0.5, 1.5]), in (0, 1)
fit_rate_min = 1e-4       # the PT curve's rates, log-spaced from fit_rate_min ...
fit_rate_max = 30.0       # ... to fit_rate_max
fit_rate_points = 25      # ... in this many points, in [5, 1000]
fit_wells = 600           # wells per rate and seed (after 100 transient ones), >= 50
fit_seeds = 2             # landscapes per rate (the same at every evaluation), >= 1
fit_max_evals = 100       # flow curves at most, in [5, 1e5]
)";
}

struct Settings {
  std::string reference, map_on, lever_sigma_0;
  double map_share_min = 0.0, hb_rate_max = 0.0, stick_slip_ratio = 0.1, tolerance = 2.0, lever_tolerance = 0.25;
  int bootstrap = 200;
  cmp::MapParams map;
  bool fit_pt = false;
  cmp::PtFitParams fit;
};

Settings settings_of(const core::Config& cfg) {
  Settings s;
  s.reference = cfg.get_string("compare.reference");
  s.map_on = cfg.get_string("compare.map_on");
  core::choice("compare.map_on", s.map_on, {"aging", "noaging", "both"});
  s.lever_sigma_0 = cfg.get_string("compare.lever_sigma_0");
  core::choice("compare.lever_sigma_0", s.lever_sigma_0, {"measured", "minimum"});
  s.map_share_min = cfg.get_double("compare.map_share_min");
  core::require(s.map_share_min >= 0 && s.map_share_min <= 1, "compare.map_share_min", s.map_share_min, "must be in [0, 1]");
  s.map.scan_decades = cfg.get_double("compare.map_scan_decades");
  s.map.scan_points = int(std::clamp<std::int64_t>(cfg.get_int("compare.map_scan_points"), -1, 1 << 30));
  s.map.min_points = int(std::clamp<std::int64_t>(cfg.get_int("compare.map_min_points"), -1, 1 << 30));
  s.map.validate("compare.");
  const auto b = cfg.get_int("compare.bootstrap");
  core::require(b >= 0 && b <= 100000, "compare.bootstrap", double(b), "must be in [0, 1e5]");
  s.bootstrap = int(b);
  s.hb_rate_max = cfg.get_double("compare.hb_rate_max");
  core::require(s.hb_rate_max >= 0, "compare.hb_rate_max", s.hb_rate_max, "must be >= 0");
  s.stick_slip_ratio = cfg.get_double("compare.stick_slip_ratio");
  core::require(s.stick_slip_ratio > 0, "compare.stick_slip_ratio", s.stick_slip_ratio, "must be > 0");
  s.tolerance = cfg.get_double("compare.tolerance");
  core::require(s.tolerance > 0, "compare.tolerance", s.tolerance, "must be > 0");
  s.lever_tolerance = cfg.get_double("compare.lever_tolerance");
  core::require(s.lever_tolerance > 0, "compare.lever_tolerance", s.lever_tolerance, "must be > 0");
  s.fit_pt = cfg.get_bool("compare.fit_pt");
  s.fit.k0 = cfg.get_double("compare.fit_k0");
  s.fit.gmax = cfg.get_double("compare.fit_gmax");
  s.fit.tau = cfg.get_double("compare.fit_tau");
  s.fit.spread = cfg.get_double("compare.fit_spread");
  s.fit.rate_min = cfg.get_double("compare.fit_rate_min");
  s.fit.rate_max = cfg.get_double("compare.fit_rate_max");
  auto int_of = [&](const char* key) { return int(std::clamp<std::int64_t>(cfg.get_int(key), -1, 1 << 30)); };
  s.fit.rate_points = int_of("compare.fit_rate_points");
  s.fit.wells = int_of("compare.fit_wells");
  s.fit.seeds = int_of("compare.fit_seeds");
  s.fit.max_evals = int_of("compare.fit_max_evals");
  s.fit.validate("compare.");
  return s;
}

std::string fmt(double v, int d = 4) { return std::isfinite(v) ? core::format_short(v, d) : "-"; }
std::string fmt(const cmp::Value& v) {
  if (!std::isfinite(v.v)) return "-";
  return core::format_short(v.v, 4) + " +- " + core::format_short(v.err, 2);
}

// One input: a run folder or a file, its curves.
struct Input {
  std::string label;
  fs::path path;
  cmp::Tier tier = cmp::Tier::file;
  std::vector<cmp::FlowCurve> curves;
  const cmp::FlowCurve* curve(bool aging) const {
    for (const auto& c : curves)
      if (c.aging == aging) return &c;
    return nullptr;
  }
};

// What is read off one curve.
struct Observed {
  cmp::HerschelBulkley hb;  // no-aging curves
  cmp::Minimum min;         // aging curves
  cmp::Fluctuation fl;
  double span_decades = NAN;
};

Observed observe(const cmp::FlowCurve& c, const Settings& s, std::uint64_t seed) {
  Observed o;
  if (!c.aging) {
    cmp::FlowCurve h = c;
    if (s.hb_rate_max > 0) {  // the points up to hb_rate_max
      cmp::FlowCurve k = c;
      k.rate.clear(), k.sigma.clear(), k.std.clear(), k.sem.clear(), k.share.clear(), k.band_rate.clear(), k.drop_max.clear();
      for (std::size_t i = 0; i < c.size(); ++i)
        if (c.rate[i] <= s.hb_rate_max)
          k.rate.push_back(c.rate[i]), k.sigma.push_back(c.sigma[i]), k.std.push_back(c.std[i]), k.sem.push_back(c.sem[i]);
      h = k;
    }
    o.hb = cmp::fit_herschel_bulkley(h, s.bootstrap, seed);
  }
  o.min = cmp::find_minimum(c, s.bootstrap, seed + 1);
  if (o.min.fall_lo > 0) o.span_decades = std::log10(o.min.fall_hi / o.min.fall_lo);
  o.fl = cmp::fluctuation(c);
  return o;
}

// The reference's points that enter a map (band share >= map_share_min where measured).
cmp::FlowCurve map_points(const cmp::FlowCurve& c, double share_min) {
  if (share_min <= 0 || c.share.empty()) return c;
  cmp::FlowCurve k = c;
  k.rate.clear(), k.sigma.clear(), k.std.clear(), k.sem.clear(), k.share.clear(), k.band_rate.clear(), k.drop_max.clear();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.share[i] >= share_min) {
      k.rate.push_back(c.rate[i]), k.sigma.push_back(c.sigma[i]), k.std.push_back(c.std[i]), k.sem.push_back(c.sem[i]);
      k.share.push_back(c.share[i]);
    }
  return k;
}

// A row of the report: an observable, each input's value (reference units), a verdict.
struct Row {
  std::string observable;
  std::vector<std::optional<cmp::Value>> values;  // per input
  std::string verdict, reason;
  //! per input: the value through the map without the map's own errors, for comparing inputs that
  //! share one map (their map errors are the same and cancel); empty: as values
  std::vector<std::optional<cmp::Value>> bare = {};
};

// The map without its errors.
cmp::AffineMap bare_map(cmp::AffineMap m) {
  m.cov.fill(0.0);
  m.a.err = m.b.err = m.log10_c.err = 0.0;
  return m;
}

// The mean field's value against each other input's: holds when every one agrees within tol.
// `group[i]`: whose map input i uses (inputs of one group share their map's errors).
std::vector<std::size_t> g_group;

void judge(Row& r, std::size_t mf, const std::vector<Input>& in, double tol, const std::string& missing = "") {
  if (mf >= in.size() || !r.values[mf]) {
    r.verdict = "-";
    r.reason = mf >= in.size() ? "no mean-field (pt) curve given" : "the mean field has no value here" + missing;
    return;
  }
  const auto m = *r.values[mf];
  std::string fails, holds;
  int compared = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (i == mf || !r.values[i]) continue;
    const auto v = *r.values[i];
    const bool shared = !r.bare.empty() && r.bare[i] && r.bare[mf] && g_group.size() == in.size() && g_group[i] == g_group[mf];
    const double err = shared ? std::hypot(r.bare[mf]->err, r.bare[i]->err) : std::hypot(m.err, v.err);
    const double z = err > 0 ? std::abs(m.v - v.v) / err : (m.v == v.v ? 0.0 : INFINITY);
    ++compared;
    const std::string t = in[i].label + " " + fmt(v.v) + " against " + fmt(m.v) + " (" +
                          (std::isfinite(z) ? fmt(z, 2) + " errors" : "no error") + ")";
    (z <= tol ? holds : fails) += (t + "; ");
  }
  if (compared == 0) {
    r.verdict = "-";
    r.reason = "no other tier has a value here" + missing;
    return;
  }
  r.verdict = fails.empty() ? "mean field holds" : "mean field fails here";
  r.reason = fails.empty() ? holds : fails;
  while (!r.reason.empty() && (r.reason.back() == ' ' || r.reason.back() == ';')) r.reason.pop_back();
  r.reason += missing;
}

void run_compare(RunOptions opt, const std::vector<std::string>& args) {
  const auto t0 = std::chrono::steady_clock::now();
  auto cfg0 = core::Config::from_defaults(compare_defaults());
  if (!opt.config_file.empty()) cfg0.merge_file(opt.config_file);
  for (const auto& s : opt.sets) cfg0.set(s);
  const Settings S = settings_of(cfg0);
  if (args.empty()) throw core::Error("compare: give at least one run folder or flow-curve file");

  // Read every input; labels by tier, numbered when a tier comes twice.
  std::vector<Input> in;
  std::map<std::string, int> seen;
  for (const auto& a : args) {
    Input x;
    x.path = a;
    x.curves = cmp::load(a);
    x.tier = x.curves.front().tier;
    const std::string base = cmp::tier_name(x.tier);
    const int k = ++seen[base];
    x.label = k == 1 ? base : base + "-" + std::to_string(k);
    for (auto& c : x.curves) c.label = x.label + (c.aging ? "" : " noaging");
    in.push_back(std::move(x));
  }
  // The reference.
  std::size_t ref = 0;
  if (S.reference == "auto") {
    for (std::size_t i = 0; i < in.size(); ++i)
      if (in[i].tier == cmp::Tier::md) {
        ref = i;
        break;
      }
  } else {
    ref = in.size();
    for (std::size_t i = 0; i < in.size(); ++i)
      if (in[i].label == S.reference) ref = i;
    if (ref == in.size()) {
      std::string labels;
      for (const auto& x : in) labels += (labels.empty() ? "" : ", ") + x.label;
      throw core::Error("compare.reference = '" + S.reference + "' is none of the inputs (" + labels + ")");
    }
  }
  std::size_t mf = in.size();  // the mean field: the first pt input that is not the reference
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i].tier == cmp::Tier::pt && i != ref) {
      mf = i;
      break;
    }
  if (mf == in.size() && in[ref].tier == cmp::Tier::pt) mf = ref;

  // Maps of every input onto the reference (the reference onto itself is the identity): the one
  // fitted on the curves compare.map_on names (all the pairs there are, if none of those), used for
  // the chart and the table; and, where both curves exist, the maps fitted on each alone (maps.csv).
  std::vector<cmp::FlowCurve> ref_points;  // the reference's curves as they enter the maps
  for (const auto& c : in[ref].curves) ref_points.push_back(map_points(c, S.map_share_min));
  auto ref_curve = [&](bool aging) -> const cmp::FlowCurve* {
    for (const auto& c : ref_points)
      if (c.aging == aging) return &c;
    return nullptr;
  };
  // which: "aging", "noaging" or "both"; names the pairs used in `on`
  auto fit_on = [&](std::size_t i, const std::string& which, std::string& on) {
    std::vector<std::pair<const cmp::FlowCurve*, const cmp::FlowCurve*>> pairs;
    on.clear();
    for (bool aging : {true, false}) {
      if ((which == "aging" && !aging) || (which == "noaging" && aging)) continue;
      const auto* a = in[i].curve(aging);
      const auto* b = ref_curve(aging);
      if (!a || !b) continue;
      pairs.push_back({a, b});
      on += (on.empty() ? "" : "+") + std::string(aging ? "aging" : "noaging");
    }
    if (pairs.empty()) return cmp::AffineMap{};
    return cmp::fit_map(pairs, S.map);
  };
  std::vector<cmp::AffineMap> maps(in.size());
  std::vector<std::string> map_on(in.size());
  g_group.assign(in.size(), 0);
  for (std::size_t i = 0; i < in.size(); ++i) g_group[i] = i;
  struct AltMap {
    std::size_t input;
    std::string on;
    cmp::AffineMap m;
  };
  std::vector<AltMap> alt;
  // Two inputs with the same PT element (pt and stack runs of the same k0 and wells) share their units.
  auto same_units = [&](std::size_t i, std::size_t j) {
    const auto& e = in[i].curves.front().element;
    return !e.empty() && e == in[j].curves.front().element;
  };
  // The inputs that share units with the reference take the identity; those that share with the
  // mean field take its map (fitted first).
  std::vector<std::size_t> order;
  if (mf < in.size()) order.push_back(mf);
  for (std::size_t i = 0; i < in.size(); ++i)
    if (i != mf) order.push_back(i);
  for (const std::size_t i : order) {
    if (i == ref || same_units(i, ref)) {
      maps[i] = cmp::identity_map();
      map_on[i] = i == ref ? "reference" : "the reference's units (same PT element)";
      g_group[i] = ref;
      continue;
    }
    if (mf < in.size() && i != mf && same_units(i, mf)) {
      maps[i] = maps[mf];
      map_on[i] = in[mf].label + "'s map (same PT element)";
      g_group[i] = mf;
      continue;
    }
    maps[i] = fit_on(i, S.map_on, map_on[i]);
    if (map_on[i].empty()) maps[i] = fit_on(i, "both", map_on[i]);
    if (map_on[i].empty())
      throw core::Error("compare: " + in[i].label + " (" + in[i].path.string() + ") and the reference " + in[ref].label +
                        " have no curves of the same kind (aging, no aging) to map");
    if (!maps[i].ok)
      throw core::Error("compare: cannot map " + in[i].label + " (" + in[i].path.string() + ") onto " + in[ref].label +
                        " (" + map_on[i] + "): " + maps[i].why + " (their rates do not overlap enough; see compare.map_scan_decades)");
    for (const std::string w : {"aging", "noaging", "both"}) {
      std::string on;
      auto m = fit_on(i, w, on);
      if (!on.empty() && on != map_on[i] && (w != "both" || on.find('+') != std::string::npos))
        alt.push_back({i, on, m});
    }
  }

  // Read off every curve.
  std::vector<std::vector<Observed>> obs(in.size());
  std::uint64_t seed = opt.seed;
  for (std::size_t i = 0; i < in.size(); ++i)
    for (const auto& c : in[i].curves) obs[i].push_back(observe(c, S, seed += 7919));
  auto observed = [&](std::size_t i, bool aging) -> const Observed* {
    for (std::size_t k = 0; k < in[i].curves.size(); ++k)
      if (in[i].curves[k].aging == aging) return &obs[i][k];
    return nullptr;
  };

  // The table of observables in the reference's units.
  std::vector<Row> rows;
  auto row = [&](const std::string& name) -> Row& {
    rows.push_back({name, std::vector<std::optional<cmp::Value>>(in.size()), "", "",
                    std::vector<std::optional<cmp::Value>>(in.size())});
    return rows.back();
  };
  const std::string ref_label = in[ref].label;
  {
    Row& r = row("yield stress sigma_c (Herschel-Bulkley, no aging)");
    for (std::size_t i = 0; i < in.size(); ++i)
      if (const auto* o = observed(i, false); o && o->hb.ok) {
        r.values[i] = cmp::map_stress(maps[i], o->hb.sigma_c);
        r.bare[i] = cmp::map_stress(bare_map(maps[i]), o->hb.sigma_c);
      }
    judge(r, mf, in, S.tolerance);
    Row& n = row("Herschel-Bulkley exponent n (no aging)");
    for (std::size_t i = 0; i < in.size(); ++i)
      if (const auto* o = observed(i, false); o && o->hb.ok) n.values[i] = o->hb.n;
    judge(n, mf, in, S.tolerance);
  }
  std::string no_min;
  {
    Row& r = row("reentrant minimum: rate");
    Row* s = nullptr;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const auto* o = observed(i, true);
      if (!o) continue;
      if (o->min.reentrant) {
        r.values[i] = cmp::map_rate(maps[i], o->min.rate);
        r.bare[i] = cmp::map_rate(bare_map(maps[i]), o->min.rate);
      } else {
        const auto* c = in[i].curve(true);
        const bool falling_top = c->sigma.back() < c->sigma[c->size() - 2];
        no_min += "; " + in[i].label + " has no minimum within its rates" +
                  (falling_top ? " (still falling at its top rate " + fmt(c->rate.back()) + ")" : "");
      }
    }
    judge(r, mf, in, S.tolerance, no_min);
    s = &row("reentrant minimum: stress");
    for (std::size_t i = 0; i < in.size(); ++i)
      if (const auto* o = observed(i, true); o && o->min.reentrant) {
        s->values[i] = cmp::map_stress(maps[i], o->min.sigma);
        s->bare[i] = cmp::map_stress(bare_map(maps[i]), o->min.sigma);
      }
    judge(*s, mf, in, S.tolerance, no_min);
    Row& d = row("depth sigma(lowest rate) - sigma_min");
    for (std::size_t i = 0; i < in.size(); ++i)
      if (const auto* o = observed(i, true); o && o->min.reentrant)
        d.values[i] = cmp::Value{maps[i].a.v * o->min.depth.v, std::abs(maps[i].a.v) * o->min.depth.err};
    judge(d, mf, in, S.tolerance, no_min);
    Row& sp = row("span of negative slope (decades of rate, ending at the lowest point)");
    for (std::size_t i = 0; i < in.size(); ++i)
      if (const auto* o = observed(i, true); o && std::isfinite(o->span_decades)) {
        const auto* c = in[i].curve(true);
        // its resolution: half the grid spacing at both ends
        std::size_t lo = 0, hi = 0;
        for (std::size_t k = 0; k < c->size(); ++k) {
          if (c->rate[k] == o->min.fall_lo) lo = k;
          if (c->rate[k] == o->min.fall_hi) hi = k;
        }
        auto gap = [&](std::size_t k, int dir) {
          const std::size_t j = dir < 0 ? (k > 0 ? k - 1 : k) : std::min(k + 1, c->size() - 1);
          return 0.5 * std::abs(std::log10(c->rate[j] / c->rate[k]));
        };
        sp.values[i] = cmp::Value{o->span_decades, std::hypot(gap(lo, -1), gap(hi, +1))};
      }
    judge(sp, mf, in, S.tolerance);
    Row& f = row("fluctuation ratio dsigma(lowest rate) / dsigma(highest rate), aging");
    for (std::size_t i = 0; i < in.size(); ++i)
      if (const auto* o = observed(i, true)) f.values[i] = o->fl.ratio;
    judge(f, mf, in, S.tolerance);
    Row& f0 = row("fluctuation ratio dsigma(lowest) / dsigma(highest), no aging");
    for (std::size_t i = 0; i < in.size(); ++i)
      if (const auto* o = observed(i, false)) f0.values[i] = o->fl.ratio;
    judge(f0, mf, in, S.tolerance);
  }

  // The lever rule: measured on each banded curve, predicted from the mean field in its units.
  struct Lever {
    std::size_t input = 0;
    cmp::MeasuredLever meas;
    cmp::AffineMap map;  // mean field -> this tier
    cmp::Value gdot_0_pred, sigma_0_used;
    std::string sigma_0_from;
    bool pred_ok = false;
    double mean_rel_dev = NAN, mean_abs_dev = NAN;
    int band_points = 0;
  };
  std::vector<Lever> levers;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto* c = in[i].curve(true);
    if (!c || c->share.empty()) continue;
    Lever L;
    L.input = i;
    L.meas = cmp::measured_lever(*c, S.stick_slip_ratio);
    if (mf < in.size() && in[mf].curve(true)) {
      const auto* P = in[mf].curve(true);
      if (same_units(i, mf)) {  // the stack is N PT interfaces of the same element: PT's units
        L.map = cmp::identity_map();
      } else if (i == ref) {
        L.map = maps[mf];
      } else {
        std::vector<std::pair<const cmp::FlowCurve*, const cmp::FlowCurve*>> pairs{{P, c}};
        L.map = cmp::fit_map(pairs, S.map);
      }
      if (L.map.ok) {
        const auto* om = observed(mf, true);
        const auto mp = cmp::apply_map(*P, L.map);
        const bool use_meas = S.lever_sigma_0 == "measured" && L.meas.plateau.ok;
        L.sigma_0_from = use_meas ? "the measured band plateau" : "the mean field's minimum (no band plateau measured)";
        if (S.lever_sigma_0 == "minimum") L.sigma_0_from = "the mean field's minimum (compare.lever_sigma_0)";
        const double s0 = use_meas ? L.meas.plateau.sigma_0.v : -INFINITY;
        const auto mr = om->min.reentrant ? cmp::map_rate(L.map, om->min.rate) : cmp::Value{0.0, 0.0};
        const auto ms = om->min.reentrant ? cmp::map_stress(L.map, om->min.sigma) : cmp::Value{0.0, 0.0};
        const auto g = cmp::gdot_0_on_rising_branch(mp.rate, mp.sigma, s0, mr.v, ms.v);
        L.pred_ok = g.ok;
        L.sigma_0_used = use_meas ? L.meas.plateau.sigma_0 : ms;
        const bool at_min = !(s0 > g.sigma_min);
        if (use_meas && at_min) L.sigma_0_from = "the mean field's minimum (the measured band plateau lies below it)";
        else if (use_meas) L.sigma_0_from = "the measured band plateau on the mean field's rising branch";
        L.gdot_0_pred = {g.gdot_0, at_min && mr.v > 0 ? mr.err : g.gdot_0 * std::log(10.0) * L.map.log10_c.err};
        if (L.pred_ok) {
          double rel = 0, ab = 0;
          for (const auto& q : L.meas.points)
            if (q.share >= (c->system_size > 0 ? 1.0 / c->system_size : 0.0) && q.share <= cmp::kBandMaxShare &&
                !q.stick_slip) {
              const double pred = cmp::lever_share(q.rate, g.gdot_0);
              rel += std::abs(pred - q.share) / q.share;
              ab += std::abs(pred - q.share) * c->system_size;
              ++L.band_points;
            }
          if (L.band_points > 0) L.mean_rel_dev = rel / L.band_points, L.mean_abs_dev = ab / L.band_points;
        }
      }
    }
    levers.push_back(std::move(L));
  }
  std::vector<Row> lever_rows;
  for (const auto& L : levers) {
    const auto& x = in[L.input];
    const std::string unit = x.tier == cmp::Tier::stack ? "layers" : x.tier == cmp::Tier::md ? "disk diameters" : "units";
    auto lrow = [&](const std::string& name) -> Row& {
      lever_rows.push_back({name + " (" + x.label + ", its units)", std::vector<std::optional<cmp::Value>>(in.size()), "", ""});
      return lever_rows.back();
    };
    Row& p = lrow("band plateau sigma_0");
    if (L.meas.plateau.ok) p.values[L.input] = L.meas.plateau.sigma_0;
    if (mf < in.size() && L.map.ok && observed(mf, true)->min.reentrant)
      p.values[mf] = cmp::map_stress(L.map, observed(mf, true)->min.sigma);
    judge(p, mf, in, S.tolerance);
    if (p.verdict != "-")
      p.reason = "the mean field's value is its minimum, " + p.reason;
    Row& g = lrow("gdot_0, the band's rate");
    if (L.meas.ok) g.values[L.input] = L.meas.gdot_0;
    if (L.pred_ok) g.values[mf] = L.gdot_0_pred;
    judge(g, mf, in, S.tolerance);
    if (g.verdict != "-") g.reason += "; predicted from " + L.sigma_0_from + ", measured: the median band rate";
    Row& w = lrow("lever rule delta / L = gdot / gdot_0: mean |predicted - measured| width");
    if (L.band_points > 0 && mf < in.size()) {
      w.values[L.input] = cmp::Value{L.mean_abs_dev, 0.0};
      const bool ok = L.mean_rel_dev <= S.lever_tolerance;
      w.verdict = ok ? "mean field holds" : "mean field fails here";
      w.reason = fmt(L.mean_abs_dev, 3) + " " + unit + " (" + fmt(100 * L.mean_rel_dev, 3) + " % of the measured width) over " +
                 std::to_string(L.band_points) + " band points, " + (ok ? "within " : "beyond ") +
                 fmt(100 * S.lever_tolerance, 3) + " %";
    } else {
      w.verdict = "-";
      w.reason = L.band_points == 0 && L.meas.ok ? "no prediction" : "no band points (share in [1/L, 0.9], no stick-slip)";
    }
    Row& t = lrow("thinnest band delta* / L");
    if (L.meas.ok) t.values[L.input] = cmp::Value{L.meas.thinnest_share, 0.0};
    t.verdict = "-";
    t.reason = "not a mean-field quantity: the mean field has no length";
    Row& gs = lrow("gdot* = gdot_0 delta* / L (stick-slip below)");
    if (L.meas.ok) gs.values[L.input] = cmp::Value{L.meas.gdot_star, L.meas.gdot_0.err * L.meas.thinnest_share};
    if (L.pred_ok && L.meas.ok)
      gs.values[mf] = cmp::Value{L.gdot_0_pred.v * L.meas.thinnest_share, L.gdot_0_pred.err * L.meas.thinnest_share};
    judge(gs, mf, in, S.tolerance);
    if (gs.verdict != "-") gs.reason += "; the mean field's with the measured delta*";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The mean field fitted to the reference's aging curve.
  std::optional<cmp::PtFit> fit;
  if (S.fit_pt) {
    const auto* target = in[ref].curve(true);
    if (!target || in[ref].tier == cmp::Tier::pt)
      throw core::Error("compare.fit_pt: the reference (" + ref_label + ") must be a tier other than pt with an aging curve");
    fit = cmp::fit_pt(*target, S.fit, S.map, opt.seed);
    if (!fit->ok) throw core::Error("compare.fit_pt: the best PT curve could not be mapped onto " + ref_label);
  }

  // Files.
  if (opt.out.empty()) opt.out = "runs/compare";
  RunContext run("compare", compare_defaults(), opt);
  {
    core::CsvWriter w(run.file("observables.csv"),
                      {"input", "curve", "tier", "aging", "observable", "value", "error", "value_ref", "error_ref"});
    for (std::size_t i = 0; i < in.size(); ++i)
      for (std::size_t k = 0; k < in[i].curves.size(); ++k) {
        const auto& c = in[i].curves[k];
        const auto& o = obs[i][k];
        auto put = [&](const std::string& name, cmp::Value v, cmp::Value r) {
          w.row_text({in[i].label, c.label, cmp::tier_name(c.tier), c.aging ? "1" : "0", name, core::format_double(v.v),
                      core::format_double(v.err), core::format_double(r.v), core::format_double(r.err)});
        };
        const auto& m = maps[i];
        if (o.hb.ok) {
          put("hb_sigma_c", o.hb.sigma_c, cmp::map_stress(m, o.hb.sigma_c));
          put("hb_a", o.hb.A, {m.a.v * o.hb.A.v * std::pow(m.c, -o.hb.n.v), m.a.v * o.hb.A.err * std::pow(m.c, -o.hb.n.v)});
          put("hb_n", o.hb.n, o.hb.n);
          put("hb_chi2_dof", {o.hb.chi2_dof, 0}, {o.hb.chi2_dof, 0});
        }
        put("min_reentrant", {o.min.reentrant ? 1.0 : 0.0, 0}, {o.min.reentrant ? 1.0 : 0.0, 0});
        if (o.min.reentrant) {
          put("min_rate", o.min.rate, cmp::map_rate(m, o.min.rate));
          put("min_sigma", o.min.sigma, cmp::map_stress(m, o.min.sigma));
          put("min_depth", o.min.depth, {m.a.v * o.min.depth.v, m.a.v * o.min.depth.err});
        }
        if (o.min.fall_lo > 0) {
          put("fall_rate_lo", {o.min.fall_lo, 0}, {m.c * o.min.fall_lo, 0});
          put("fall_rate_hi", {o.min.fall_hi, 0}, {m.c * o.min.fall_hi, 0});
        }
        put("dsigma_low", o.fl.low, {m.a.v * o.fl.low.v, m.a.v * o.fl.low.err});
        put("dsigma_high", o.fl.high, {m.a.v * o.fl.high.v, m.a.v * o.fl.high.err});
        put("dsigma_ratio", o.fl.ratio, o.fl.ratio);
      }
    w.commit();
  }
  {
    core::CsvWriter w(run.file("maps.csv"), {"curve", "reference", "fit_on", "used", "a", "a_err", "b", "b_err", "c",
                                             "log10_c", "log10_c_err", "chi2_dof", "points"});
    auto put = [&](std::size_t i, const std::string& on, const cmp::AffineMap& m, bool used) {
      w.row_text({in[i].label, ref_label, on, used ? "1" : "0", core::format_double(m.a.v), core::format_double(m.a.err),
                  core::format_double(m.b.v), core::format_double(m.b.err), core::format_double(m.c),
                  core::format_double(m.log10_c.v), core::format_double(m.log10_c.err), core::format_double(m.chi2_dof),
                  std::to_string(m.points)});
    };
    for (std::size_t i = 0; i < in.size(); ++i) put(i, map_on[i], maps[i], true);
    for (const auto& x : alt)
      if (x.m.ok) put(x.input, x.on, x.m, false);
    w.commit();
    core::CsvWriter r(run.file("residuals.csv"), {"curve", "reference", "aging", "rate", "sigma", "mapped", "residual"});
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (i == ref) continue;
      // the residuals at every point of the reference's curves, fitted on or not
      for (bool aging : {true, false}) {
        const auto* a = in[i].curve(aging);
        const auto* b = in[ref].curve(aging);
        if (!a || !b) continue;
        const cmp::AffineMap& m = maps[i];  // the fitted map at every point of b
        for (std::size_t j = 0; j < b->size(); ++j) {
          const double ra = b->rate[j] / m.c;
          const bool inside = ra >= a->rate.front() * (1 - 1e-12) && ra <= a->rate.back() * (1 + 1e-12);
          double semA = 0;
          const double mapped = inside ? m.a.v * cmp::sigma_at(*a, ra, &semA) + m.b.v : NAN;
          const double res = inside ? (b->sigma[j] - mapped) / std::sqrt(b->sem[j] * b->sem[j] + m.a.v * m.a.v * semA * semA + 1e-300)
                                    : NAN;
          r.row_text({in[i].label, ref_label, aging ? "1" : "0", core::format_double(b->rate[j]),
                      core::format_double(b->sigma[j]), core::format_double(mapped), core::format_double(res)});
        }
      }
    }
    r.commit();
  }
  {
    core::CsvWriter w(run.file("curves.csv"), {"curve", "tier", "aging", "rate", "sigma_mean", "sigma_std", "sigma_sem"});
    for (std::size_t i = 0; i < in.size(); ++i)
      for (const auto& c : in[i].curves) {
        const auto m = cmp::apply_map(c, maps[i]);
        for (std::size_t j = 0; j < m.size(); ++j)
          w.row_text({c.label, cmp::tier_name(c.tier), c.aging ? "1" : "0", core::format_double(m.rate[j]),
                      core::format_double(m.sigma[j]), core::format_double(m.std[j]), core::format_double(m.sem[j])});
      }
    if (fit) {
      const auto m = cmp::apply_map(fit->curve, fit->map);
      for (std::size_t j = 0; j < m.size(); ++j)
        w.row_text({"pt fit", "pt", "1", core::format_double(m.rate[j]), core::format_double(m.sigma[j]),
                    core::format_double(m.std[j]), core::format_double(m.sem[j])});
    }
    w.commit();
  }
  {
    core::CsvWriter w(run.file("lever.csv"), {"curve", "tier", "rate", "sigma", "share", "band_regime", "stick_slip",
                                              "share_predicted", "share_measured_rule", "system_size", "width",
                                              "width_predicted", "deviation", "gdot_0_predicted", "gdot_0_measured"});
    for (const auto& L : levers) {
      const auto& x = in[L.input];
      const auto* c = x.curve(true);
      const double smin = c->system_size > 0 ? 1.0 / c->system_size : 0.0;
      for (const auto& q : L.meas.points) {
        const bool band = q.share >= smin && q.share <= cmp::kBandMaxShare && !q.stick_slip;
        const double pred = L.pred_ok ? cmp::lever_share(q.rate, L.gdot_0_pred.v) : NAN;
        const double own = L.meas.ok ? cmp::lever_share(q.rate, L.meas.gdot_0.v) : NAN;
        w.row_text({c->label, cmp::tier_name(x.tier), core::format_double(q.rate), core::format_double(q.sigma),
                    core::format_double(q.share), band ? "1" : "0", q.stick_slip ? "1" : "0", core::format_double(pred),
                    core::format_double(own), core::format_double(c->system_size),
                    core::format_double(q.share * c->system_size), core::format_double(pred * c->system_size),
                    core::format_double((pred - q.share) * c->system_size), core::format_double(L.pred_ok ? L.gdot_0_pred.v : NAN),
                    core::format_double(L.meas.ok ? L.meas.gdot_0.v : NAN)});
      }
    }
    w.commit();
  }
  if (fit) {
    core::CsvWriter w(run.file("fit_pt.csv"), {"eval", "k0", "gmax", "tau", "spread", "chi2_dof"});
    for (std::size_t k = 0; k < fit->evals.size(); ++k) {
      const auto& e = fit->evals[k];
      w.row({double(k), e.k0, e.gmax, e.tau, e.spread, e.chi2_dof});
    }
    w.commit();
    core::CsvWriter r(run.file("fit_residuals.csv"), {"rate", "sigma", "mapped", "residual"});
    for (const auto& q : fit->map.residuals) r.row({q.rate, q.sigma, q.mapped, q.residual});
    r.commit();
  }
  std::vector<Row> all = rows;
  all.insert(all.end(), lever_rows.begin(), lever_rows.end());
  {
    core::CsvWriter w(run.file("compare.csv"), {"observable", "input", "value", "error", "verdict", "reason"});
    for (const auto& r : all)
      for (std::size_t i = 0; i < in.size(); ++i)
        if (r.values[i])
          w.row_text({"\"" + r.observable + "\"", in[i].label, core::format_double(r.values[i]->v),
                      core::format_double(r.values[i]->err), r.verdict, "\"" + r.reason + "\""});
    w.commit();
  }
  // report.md
  {
    std::ostringstream md;
    md << "# agingshear compare\n\n";
    md << "Inputs:\n\n";
    for (std::size_t i = 0; i < in.size(); ++i) {
      md << "- **" << in[i].label << "**: `" << in[i].path.string() << "` (";
      for (std::size_t k = 0; k < in[i].curves.size(); ++k)
        md << (k ? ", " : "") << in[i].curves[k].file.filename().string() << ", " << in[i].curves[k].size() << " rates";
      md << ")" << (i == ref ? " -- the reference: every value below is in its units" : "")
         << (i == mf ? " -- the mean field" : "") << "\n";
    }
    md << "\n## Maps onto " << ref_label << "\n\n";
    md << "sigma_" << ref_label << " = a sigma + b, gdot_" << ref_label
       << " = c gdot, fitted by weighted least squares on the curves named (errors: 1 sd, scaled by sqrt(chi2/dof) when above 1).\n\n";
    md << "| curve | fitted on | a | b | c | log10 c | chi2/dof | points |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    auto map_row = [&](std::size_t i, const std::string& on, const cmp::AffineMap& m, bool used) {
      if (!m.ok) {
        md << "| " << in[i].label << " | " << on << " | no map: " << m.why << " | | | | | |\n";
        return;
      }
      const bool degenerate = m.a.err > std::abs(m.a.v);
      md << "| " << in[i].label << " | " << (used ? "**" + on + "** (used)" : on) << (degenerate ? " (degenerate: a and c trade off)" : "")
         << " | " << fmt(m.a) << " | " << fmt(m.b) << " | " << fmt(m.c) << " | " << fmt(m.log10_c) << " | "
         << fmt(m.chi2_dof, 3) << " | " << m.points << " |\n";
    };
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (i == ref) continue;
      map_row(i, map_on[i], maps[i], true);
      for (const auto& x : alt)
        if (x.input == i) map_row(i, x.on, x.m, false);
    }
    md << "\n## Observables\n\n";
    md << "Values in " << ref_label << "'s units after the map (exponents, decades and ratios need no map). Verdict: the "
       << "mean field (" << (mf < in.size() ? in[mf].label : std::string("none")) << ") against every other tier, agreeing "
       << "within " << fmt(S.tolerance, 3) << " combined errors.\n\n";
    md << "| observable |";
    for (const auto& x : in) md << " " << x.label << " |";
    md << " verdict | why |\n| --- |";
    for (std::size_t i = 0; i < in.size(); ++i) md << " --- |";
    md << " --- | --- |\n";
    for (const auto& r : all) {
      md << "| " << r.observable << " |";
      for (std::size_t i = 0; i < in.size(); ++i) md << " " << (r.values[i] ? fmt(*r.values[i]) : "-") << " |";
      md << " " << r.verdict << " | " << r.reason << " |\n";
    }
    if (fit) {
      const auto& f = *fit;
      md << "\n## The mean field fitted to " << ref_label << "\n\n";
      md << "PT (exp_saturation, wells uniform in [1 - spread, 1 + spread]) fitted by Nelder-Mead to " << ref_label
         << "'s aging curve through the map, " << f.evals.size() << " flow curves in " << fmt(f.seconds, 3)
         << " s: chi2/dof " << fmt(f.chi2_dof_start, 4) << " at the start (k0 = " << fmt(S.fit.k0) << ", gmax = "
         << fmt(S.fit.gmax) << ", tau = " << fmt(S.fit.tau) << ", spread = " << fmt(S.fit.spread) << "), "
         << fmt(f.chi2_dof, 4) << " at the best, over " << f.map.points << " points with " << fmt(f.dof, 3)
         << " degrees of freedom (points - 3 map - 4 PT parameters" << (f.dof <= 0 ? ": none, so the curve does not constrain the parameters; the errors below are the local curvature only" : "")
         << "; `fit_pt.csv`, `fit_residuals.csv`; the curve `pt fit` in `curves.csv`).\n\n";
      md << "| parameter | best | error (from the curvature of chi2) |\n| --- | --- | --- |\n";
      md << "| k0 | " << fmt(f.k0.v) << " | " << fmt(f.k0.err, 2) << " |\n| gmax | " << fmt(f.gmax.v) << " | "
         << fmt(f.gmax.err, 2) << " |\n| tau | " << fmt(f.tau.v) << " | " << fmt(f.tau.err, 2) << " |\n| spread | "
         << fmt(f.spread.v) << " | " << fmt(f.spread.err, 2) << " |\n";
      md << "| map a, b, c | " << fmt(f.map.a.v) << ", " << fmt(f.map.b.v) << ", " << fmt(f.map.c) << " | " << fmt(f.map.a.err, 2)
         << ", " << fmt(f.map.b.err, 2) << ", log10 c +- " << fmt(f.map.log10_c.err, 2) << " |\n";
    }
    md << "\nFiles: `compare.csv` (this table), `observables.csv` (every curve, own and reference units), `maps.csv`, "
          "`residuals.csv` (the map at every reference point), `curves.csv` (every curve in the reference's units), "
          "`lever.csv` (band shares measured and predicted); `compare_curves.png`, `compare_lever.png`.\n";
    core::AtomicFile f(run.file("report.md"));
    f.stream() << md.str();
    f.commit();
  }
  auto& info = run.info;
  nlohmann::json jin = nlohmann::json::array();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto& m = maps[i];
    jin.push_back({{"label", in[i].label}, {"path", in[i].path.string()}, {"tier", cmp::tier_name(in[i].tier)},
                   {"map", {{"a", m.a.v}, {"a_err", m.a.err}, {"b", m.b.v}, {"b_err", m.b.err}, {"c", m.c},
                            {"log10_c_err", m.log10_c.err}, {"chi2_dof", m.chi2_dof}, {"points", m.points}, {"fit_on", map_on[i]}}}});
  }
  info.result("inputs", jin);
  info.result("reference", ref_label);
  info.result("mean_field", mf < in.size() ? in[mf].label : "");
  nlohmann::json jl = nlohmann::json::array();
  for (const auto& L : levers)
    jl.push_back({{"curve", in[L.input].label}, {"gdot_0_measured", L.meas.gdot_0.v}, {"gdot_0_measured_err", L.meas.gdot_0.err},
                  {"gdot_0_predicted", L.pred_ok ? L.gdot_0_pred.v : NAN}, {"gdot_0_predicted_err", L.gdot_0_pred.err},
                  {"sigma_0", L.meas.plateau.sigma_0.v}, {"sigma_0_err", L.meas.plateau.sigma_0.err},
                  {"thinnest_share", L.meas.thinnest_share}, {"gdot_star", L.meas.gdot_star},
                  {"mean_abs_width_deviation", L.mean_abs_dev}, {"mean_rel_width_deviation", L.mean_rel_dev},
                  {"band_points", L.band_points}});
  info.result("lever", jl);
  int holds = 0, fails = 0;
  for (const auto& r : all) holds += r.verdict == "mean field holds", fails += r.verdict == "mean field fails here";
  info.result("verdicts_holds", holds);
  info.result("verdicts_fails", fails);
  info.result("compare_seconds", seconds);
  if (fit) {
    const auto& f = *fit;
    info.result("fit_pt", {{"k0", f.k0.v}, {"k0_err", f.k0.err}, {"gmax", f.gmax.v}, {"gmax_err", f.gmax.err},
                           {"tau", f.tau.v}, {"tau_err", f.tau.err}, {"spread", f.spread.v}, {"spread_err", f.spread.err},
                           {"chi2_dof", f.chi2_dof}, {"dof", f.dof}, {"chi2_dof_start", f.chi2_dof_start}, {"a", f.map.a.v},
                           {"b", f.map.b.v}, {"c", f.map.c}, {"evaluations", f.evals.size()}, {"seconds", f.seconds}});
  }
  run.plot("compare.py", {run.out.string(), ref_label});
  run.finish("compare: " + std::to_string(in.size()) + " inputs in " + ref_label + "'s units, " + std::to_string(holds) +
             " observables where the mean field holds, " + std::to_string(fails) + " where it fails (" + fmt(seconds, 3) +
             " s) -> " + (run.out / "report.md").string());
}

}  // namespace

void register_compare(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "compare", "Compare flow curves of pt, stack and md flowcurve runs ([compare]): maps onto a reference, the "
                 "lever rule against measured bands; report.md, compare.csv, compare_curves.png, compare_lever.png");
  auto opt = add_run_options(cmd, "");
  auto inputs = std::make_shared<std::vector<std::string>>();
  cmd->add_option("inputs", *inputs, "Run folders (of pt/stack/md flowcurve) or flow-curve CSV files");
  add_print_defaults(cmd, "compare", compare_defaults());
  cmd->callback([cmd, opt, inputs] {
    if (cmd->get_subcommand("defaults")->parsed()) return;
    run_compare(*opt, *inputs);
  });
}

}  // namespace cli
