// cli/md_events.hpp -- what md stickslip and md stop share to catalogue a run's stress drops with
// events/: the trace's samples from a step on, and the columns of their events.csv.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "events/catalogue.hpp"

namespace cli {

//! The rows of an md trace.csv with step >= from_step as events samples (t, sigma_xy, kinetic
//! as the activity, step).
std::vector<events::Sample> md_trace_samples(const std::filesystem::path& trace, std::int64_t from_step);

//! The columns every md events file starts with, then `extra`.
std::vector<std::string> event_columns(const std::vector<std::string>& extra);
//! An event's values in those columns, then `extra`.
std::vector<double> event_row(const events::Event& ev, const std::vector<double>& extra);

}  // namespace cli
