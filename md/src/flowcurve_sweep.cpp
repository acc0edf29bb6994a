// md/src/flowcurve_sweep.cpp -- the flow-curve sweep: points side by side, each in its folder,
// finished ones read back.
#include <algorithm>
#include <fstream>
#include <mutex>
#include <numeric>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/threads.hpp"
#include "md/flowcurve.hpp"

namespace md {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// What a point depends on (a point.json with other values is run again).
json fingerprint(const Params& p, const aging::Aging& a, const FlowCurveSpec& s, double rate, std::size_t n) {
  return {{"rate", rate}, {"v0", p.v0}, {"alpha", p.alpha}, {"dt", p.dt}, {"damping", p.damping},
          {"pressure", p.pressure}, {"barostat", int(p.barostat)}, {"skin", p.skin},
          {"aging", aging::kind_name(a.law)}, {"g_at_100", a.value(100.0)}, {"frozen", a.frozen},
          {"n", n}, {"check_strain", s.check_strain}, {"strain_min", s.strain_min},
          {"window_min", s.window_min}, {"sem_target", s.sem_target}, {"strain_max", s.strain_max},
          {"time_max", s.time_max}, {"sample_every", s.sample_every}, {"profile_bins", s.profile_bins},
          {"band_threshold", s.band_threshold}};
}

json to_json(const FlowCurvePoint& p) {
  return {{"rate", p.rate}, {"v0", p.v0}, {"sigma_mean", p.sigma_mean}, {"sigma_std", p.sigma_std},
          {"sigma_sem", p.sigma_sem}, {"strain_skipped", p.strain_skipped}, {"strain_used", p.strain_used},
          {"drift", p.drift}, {"drift_sem", p.drift_sem}, {"converged", p.converged},
          {"sigma_xy_diss", p.sigma_xy_diss}, {"p_xx", p.p_xx}, {"p_yy", p.p_yy}, {"l_y", p.l_y},
          {"mean_g", p.mean_g}, {"band_share", p.band.share}, {"band_sliding", p.band.sliding},
          {"band_width", p.band.width}, {"band_centre", p.band.centre}, {"band_rate", p.band.rate},
          {"steps", p.steps}, {"wall_seconds", p.wall_seconds}, {"profile", p.profile}, {"local", p.local}};
}

FlowCurvePoint from_json(const json& j) {
  FlowCurvePoint p;
  p.rate = j.at("rate"), p.v0 = j.at("v0"), p.sigma_mean = j.at("sigma_mean"), p.sigma_std = j.at("sigma_std");
  p.sigma_sem = j.at("sigma_sem"), p.strain_skipped = j.at("strain_skipped"), p.strain_used = j.at("strain_used");
  p.drift = j.at("drift"), p.drift_sem = j.at("drift_sem"), p.converged = j.at("converged");
  p.sigma_xy_diss = j.at("sigma_xy_diss"), p.p_xx = j.at("p_xx"), p.p_yy = j.at("p_yy"), p.l_y = j.at("l_y");
  p.mean_g = j.at("mean_g"), p.band.share = j.at("band_share"), p.band.sliding = j.at("band_sliding");
  p.band.width = j.at("band_width"), p.band.centre = j.at("band_centre"), p.band.rate = j.at("band_rate");
  p.steps = j.at("steps"), p.wall_seconds = j.at("wall_seconds");
  p.profile = j.at("profile").get<std::vector<double>>();
  p.local = j.at("local").get<std::vector<double>>();
  return p;
}

// A finished point of the same parameters, if its folder holds one.
bool load(const fs::path& dir, const json& fp, FlowCurvePoint& out) {
  std::ifstream f(dir / "point.json");
  if (!f) return false;
  try {
    const json j = json::parse(f);
    if (j.at("parameters") != fp) return false;
    out = from_json(j.at("results"));
    return true;
  } catch (const std::exception&) {
    return false;  // damaged or of another version: run again
  }
}

void save(const fs::path& dir, const json& fp, const FlowCurvePoint& p) {
  core::ensure_directory(dir);
  core::CsvWriter tr(dir / "trace.csv", {"t", "strain", "sigma_xy", "sigma_xy_diss", "p_xx", "p_yy", "l_y", "mean_g"});
  for (const auto& r : p.trace) tr.row(r);
  tr.commit();
  core::CsvWriter pr(dir / "profile.csv", {"row", "y_over_ly", "v_x", "local_rate"});
  const std::size_t n = p.profile.size();
  for (std::size_t k = 0; k < n; ++k)
    pr.row({double(k), (double(k) + 0.5) / double(n), p.profile[k], p.local[k]});
  pr.commit();
  core::write_file_atomic(dir / "point.json", json{{"parameters", fp}, {"results", to_json(p)}}.dump(1) + "\n");
}

}  // namespace

FlowCurveSweep flow_curve_sweep(const Particles& packing, const LeesEdwardsBox& box, const Params& params,
                                const aging::Aging& aging, const FlowCurveSpec& spec, bool reference,
                                const fs::path& points_dir,
                                const std::function<void(const FlowCurvePoint&)>& point_done,
                                const std::function<bool()>& stop) {
  spec.validate();
  struct Task {
    bool with_aging;
    std::size_t index;
    double rate;
  };
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < spec.rates.size(); ++i) tasks.push_back({true, i, spec.rates[i]});
  if (reference)
    for (std::size_t i = 0; i < spec.rates.size(); ++i) tasks.push_back({false, i, spec.rates[i]});
  // the costliest (the lowest rates, up to the time cap) first, so the last ones are short
  std::stable_sort(tasks.begin(), tasks.end(), [](const Task& a, const Task& b) { return a.rate < b.rate; });

  FlowCurveSweep sw;
  sw.aging.resize(spec.rates.size());
  if (reference) sw.reference.resize(spec.rates.size());
  Params ref = params;
  ref.v0 = 0.0;
  const aging::Aging none{aging::Constant{0.0}, aging.frozen};
  const int engine_threads = core::threads() > 1 && tasks.size() > 1 ? 1 : 0;
  std::mutex m;
  std::vector<char> stopped(tasks.size(), 0), ran(tasks.size(), 0);
  core::parallel_for(tasks.size(), [&](std::size_t t) {
    const Task& task = tasks[t];
    const Params& p = task.with_aging ? params : ref;
    const aging::Aging& a = task.with_aging ? aging : none;
    const fs::path dir = points_dir / ((task.with_aging ? "aging_" : "noaging_") + std::to_string(task.index) +
                                       "_rate_" + core::format_short(task.rate));
    const json fp = fingerprint(p, a, spec, task.rate, packing.size());
    FlowCurvePoint pt;
    if (!load(dir, fp, pt)) {
      if (stop && stop()) {
        stopped[t] = 1;
        return;
      }
      pt = flow_curve_point(packing, box, p, a, task.rate, spec, engine_threads, stop);
      if (pt.stopped) {  // ended early: not kept (a point finished before the request is)
        stopped[t] = 1;
        return;
      }
      save(dir, fp, pt);
      ran[t] = 1;
    }
    pt.trace.clear();  // in the point's trace.csv
    (task.with_aging ? sw.aging : sw.reference)[task.index] = pt;
    if (point_done) {
      std::lock_guard lock(m);
      point_done(pt);
    }
  });
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    sw.stopped = sw.stopped || stopped[t];
    if (ran[t]) ++sw.points_run;
    else if (!stopped[t]) ++sw.points_loaded;
  }
  return sw;
}

}  // namespace md
