// tests/pt_model/support.hpp -- what the tier-1 tests share: the paper's element, a quadrature, an
// observer that keeps every record, and a run of one landscape.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "core/rng.hpp"
#include "pt_model/drivers.hpp"
#include "pt_model/landscape.hpp"
#include "pt_model/model.hpp"
#include "pt_model/params.hpp"
#include "pt_model/propagator.hpp"
#include "pt_model/solver.hpp"

namespace pt::test {

//! The paper's element (k0 = 0.3, Delta in [0.5, 1.5]) with exp_saturation aging (Gmax = 4,
//! tau = 10), or without aging (G = 1).
ModelParams paper(bool aging_on);

//! int_a^b f by GSL's adaptive Gauss-Kronrod rule (61 points), relative tolerance 1e-13.
double quad(const std::function<double(double)>& f, double a, double b);

//! Keeps every well left and every sample of a run.
struct Records : Observer {
  std::vector<WellRecord> wells;
  std::vector<Sample> samples;
  void on_well(const WellRecord& r) override { wells.push_back(r); }
  void on_sample(const Sample& s) override { samples.push_back(s); }
};

//! `wells` wells of landscape RandomStream(seed) at `rate`, sampled every sample_dt (0: never).
Records run(const ModelParams& mp, SolverParams sp, double rate, std::int64_t wells, std::uint64_t seed = 7,
            double sample_dt = 0.0);

//! The time average of sigma over the wells after the first `skip`.
double mean_sigma(const Records& r, std::size_t skip = 0);

}  // namespace pt::test

using namespace pt;
using namespace pt::test;
