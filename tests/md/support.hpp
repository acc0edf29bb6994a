// tests/md/support.hpp -- what the MD tests share: aging laws, small systems, bit comparison.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "core/rng.hpp"
#include "core/threads.hpp"
#include "md/engine.hpp"
#include "md/evaluators.hpp"
#include "md/fast_log.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"
#include "md/tuning.hpp"


namespace md::test {

aging::Aging log_aging();
aging::Aging const_aging(double g);
//! A dense random liquid (overlapping disks) with random velocities.
void liquid(std::size_t n, double phi, std::uint64_t seed, double vscale, Particles& p, LeesEdwardsBox& box);
//! No dissipation, no attraction, no overlap stop.
Params conservative();
double total_energy(const Engine& e);
struct Packing {
  Particles p;
  LeesEdwardsBox box;
};
//! A small packing prepared at P = 0.2 (once per process), shared by several tests.
const Packing& packing200();
//! The 200-disk packing tiled k x k.
std::pair<Particles, LeesEdwardsBox> tiled_packing(int k);
//! `steps` steps of e: the stress, L_y and the force on particle 1234 after each.
std::vector<double> step_trace(Engine& e, int steps);
//! 300 steps of shear (step_trace) on `threads` threads.
std::vector<double> shear_trace(const Particles& p, const LeesEdwardsBox& box, Barostat baro, int threads);
void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace md::test

using namespace md;
using namespace md::test;
