// cli/md_events.cpp -- see cli/md_events.hpp.
#include "cli/md_events.hpp"

#include "core/csv.hpp"

namespace cli {

std::vector<events::Sample> md_trace_samples(const std::filesystem::path& trace, std::int64_t from_step) {
  const core::CsvTable table = core::read_csv(trace);
  const auto t = table.values("t"), sigma = table.values("sigma_xy"), ke = table.values("kinetic"),
             step = table.values("step");
  std::vector<events::Sample> samples;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (step[i] >= double(from_step)) samples.push_back({t[i], sigma[i], ke[i], std::int64_t(step[i])});
  return samples;
}

std::vector<std::string> event_columns(const std::vector<std::string>& extra) {
  std::vector<std::string> c = {"index",    "t_start",  "t_end",    "duration",      "sigma_start", "sigma_end",
                                "drop",     "size",     "step_start", "step_end",    "activity_peak", "truncated"};
  c.insert(c.end(), extra.begin(), extra.end());
  return c;
}

std::vector<double> event_row(const events::Event& ev, const std::vector<double>& extra) {
  std::vector<double> r = {double(ev.index), ev.t_start, ev.t_end, ev.duration, ev.sigma_start, ev.sigma_end,
                           ev.drop, ev.size, double(ev.step_start), double(ev.step_end), ev.activity_peak,
                           ev.truncated ? 1.0 : 0.0};
  r.insert(r.end(), extra.begin(), extra.end());
  return r;
}

}  // namespace cli
