// md/config.hpp -- the MD tools' configuration: documented defaults and validated structs.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "md/engine.hpp"
#include "md/flowcurve.hpp"
#include "md/protocols.hpp"

namespace md {

//! The [md] and [aging] sections (aging.kind = log) with every key documented.
std::string default_toml();
//! The same with other defaults for some [md] keys (a protocol's paper values), e.g.
//! {{"v0", "0.0067"}}: each named line keeps its comment, marked "(this command's default)".
std::string default_toml_with(const std::vector<std::pair<std::string, std::string>>& md_values);
//! Engine parameters from [md] (barostat from md.barostat: "normal" or "none"), validated.
Params params_from_config(const core::Config& cfg);
PrepareSpec prepare_from_config(const core::Config& cfg);
ShearSpec shear_from_config(const core::Config& cfg);
//! The output intervals of a run (md.sample_every, md.snapshot_every, md.checkpoint_every),
//! validated; strain and time left 0 (a schedule gives the lengths).
ShearSpec output_from_config(const core::Config& cfg);
FlowCurveSpec flowcurve_from_config(const core::Config& cfg);

}  // namespace md
