// events/src/config.cpp -- the `[events]` section.
#include "events/config.hpp"

#include <limits>

#include "core/validate.hpp"

namespace events {

std::string default_toml() {
  return R"([events]
# The noise floor is measured from the trace: floor = 1.4826 * MAD of the sample-to-sample
# increments (their robust standard deviation), baseline = their median.
k = 5.0                    # an event is a drop >= max(k * floor, min_drop), > 0
step_k = 2.0               # an increment is a clear decrease below baseline - step_k * floor (a clear rise ends a drop), in [0, k]
min_drop = 0.0             # the smallest drop counted, in stress units, whatever the floor, >= 0
gap = 2                    # calm increments in a row a drop may contain (its allowed upward noise), >= 0
system_size = 1.0          # size = drop * system_size (a moment-like size; e.g. the number of disks or layers), > 0
trace_file = "auto"        # in a run folder: auto = trace.csv, else stop_trace_aging.csv; or a file name
time_column = "t"          # the time column
sigma_column = "auto"      # auto = sigma, else sigma_xy; or a column name
activity_column = "auto"   # peak per event: auto = kinetic (md), else max_rate (stack stop), else none; none; or a name
step_column = "auto"       # auto = step if the file has it, else none; none; or a name
)";
}

CatalogueSpec spec_from_config(const core::Config& cfg) {
  CatalogueSpec s;
  s.k = cfg.get_double("events.k");
  s.step_k = cfg.get_double("events.step_k");
  s.min_drop = cfg.get_double("events.min_drop");
  const auto gap = cfg.get_int("events.gap");
  core::require(gap >= 0 && gap <= 1000000, "events.gap", double(gap), "must be in [0, 1e6]");
  s.gap = int(gap);
  s.system_size = cfg.get_double("events.system_size");
  s.validate();
  return s;
}

TraceColumns columns_from_config(const core::Config& cfg) {
  TraceColumns c;
  c.time = cfg.get_string("events.time_column");
  c.sigma = cfg.get_string("events.sigma_column");
  c.activity = cfg.get_string("events.activity_column");
  c.step = cfg.get_string("events.step_column");
  return c;
}

}  // namespace events
