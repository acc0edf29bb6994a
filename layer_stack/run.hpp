// layer_stack/run.hpp -- the stack driven at one rate, and what is measured.
//
// Observables after a transient, at imposed rate gdot (per layer):
//   sigma_mean, sigma_std = sqrt(<sigma^2> - <sigma>^2), sigma_sem (`blocks` block means)
//                                          from samples (core::sample_stats)
//   slip-rate profile r_i = (x_i(t2) - x_i(t1)) / (t2 - t1)  per frame and over the whole run
//   band (band.hpp) per window of frames and for the whole run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "layer_stack/band.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stack.hpp"

namespace layer_stack {

struct RunParams {
  double rate = 0.01;
  double strain = 40.0;            //!< gdot t averaged after the transient
  double transient_strain = 10.0;
  int samples = 4000;
  int frames = 200;
  int band_window = 10;
  double band_threshold = 0.5;
  int blocks = 16;
  bool keep_profile = true;        //!< store the per-frame profiles (run) or not (sweeps)
  void validate(const std::string& prefix = "stack.") const;
};

struct RunResult {
  double rate = 0.0;
  std::vector<double> t, sigma;                //!< stress samples
  std::vector<double> frame_t;                 //!< frame ends
  std::vector<std::vector<double>> profile;    //!< per frame: slip rate of each layer
  std::vector<Band> frame_bands;               //!< per frame: band of the last band_window frames
  std::vector<double> mean_profile;            //!< slip rate of each layer over the whole window
  Band band;                                   //!< band of mean_profile
  //! Averages over the frames of the band of each window (band_window frames): the band as
  //! it is at each moment, even when it moves (width, rate, sliding, clusters as in Band).
  double window_width = 0.0, window_rate = 0.0, window_sliding = 0.0, window_clusters = 0.0;
  double sigma_mean = 0.0, sigma_std = 0.0, sigma_sem = 0.0;
  double drop_max = 0.0;                       //!< largest stress drop (monotone descent of the samples)
  std::int64_t crossings = 0;                  //!< crossings after the transient
  std::int64_t crossings_total = 0;
  SolverStats stats;
  double cpu_seconds = 0.0;
};

//! Drives the stack at p.rate and measures (see the header).
RunResult run_stack(const StackParams& stack, const SolverParams& solver, const RunParams& p,
                    const core::RandomStream& root);

//! Goes on from the integrator's current state: sets the drive rate to p.rate (if it differs),
//! skips p.transient_strain, then measures over p.strain.
RunResult continue_run(Integrator& integ, const RunParams& p);


}  // namespace layer_stack
