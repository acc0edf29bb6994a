// events/config.hpp -- the `[events]` keys: their documented defaults and the structs they fill.
#pragma once

#include <limits>
#include <string>

#include "core/config.hpp"
#include "events/catalogue.hpp"
#include "events/omori.hpp"
#include "events/ratestate.hpp"
#include "events/size_stats.hpp"
#include "events/trace_reader.hpp"

namespace events {

//! The documented default `[events]` section (also the schema of its keys).
std::string default_toml();

//! The detection spec of a configuration with an `[events]` section, validated (errors name the key).
CatalogueSpec spec_from_config(const core::Config& cfg);

//! The columns to read (events.time_column, sigma_column, activity_column, step_column).
TraceColumns columns_from_config(const core::Config& cfg);

//! The statistics' keys: which events, the size statistics, the Omori window, the histograms.
struct StatsSpec {
  SizeStatsSpec sizes;
  double t_min = -std::numeric_limits<double>::infinity();  //!< statistics of the events with t_min <= t_start <= t_max
  double t_max = std::numeric_limits<double>::infinity();
  bool omori = false;         //!< fit Omori-Utsu in [omori_start + omori_skip, omori_end]
  double omori_start = 0.0;   //!< the main shock / stop: t = 0 of the law
  double omori_skip = 0.0;    //!< >= 0
  double omori_end = -1.0;    //!< < 0: the trace's last time
  std::string omori_control;  //!< a control trace or run folder ("" none), catalogued with the same thresholds
  std::size_t omori_bins = 20;
  std::size_t waiting_bins = 30;
  bool ratestate = false;          //!< fit the Dieterich-Ruina law to a rate-step run
  RateStateParams rs_guess;        //!< its starting values (sigma0: the trace's)
  std::size_t rs_points = 2000;    //!< samples the fit takes (the trace thinned)
  std::size_t rs_first_segment = 1;  //!< first schedule segment fitted; the one before is steady
  //! Throws core::Error naming the key unless every field is in range.
  void validate() const;
  //! The Omori window over a trace that ends at t_last.
  OmoriWindow omori_window(double t_last) const;
};

//! The statistics' spec of a configuration with an `[events]` section (the bootstrap seeded by
//! `seed`), validated (errors name the key).
StatsSpec stats_spec_from_config(const core::Config& cfg, std::uint64_t seed);

}  // namespace events
