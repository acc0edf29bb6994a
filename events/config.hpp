// events/config.hpp -- the `[events]` keys: their documented defaults and the structs they fill.
#pragma once

#include <string>

#include "core/config.hpp"
#include "events/catalogue.hpp"
#include "events/trace_reader.hpp"

namespace events {

//! The documented default `[events]` section (also the schema of its keys).
std::string default_toml();

//! The detection spec of a configuration with an `[events]` section, validated (errors name the key).
CatalogueSpec spec_from_config(const core::Config& cfg);

//! The columns to read (events.time_column, sigma_column, activity_column, step_column).
TraceColumns columns_from_config(const core::Config& cfg);

}  // namespace events
