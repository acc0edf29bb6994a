// layer_stack/stop.hpp -- the stop-driving protocol: drive into a band, stop the drive, wait with
// aging on (or every clock frozen, the control), and catalogue what slips: the relaxation, then
// the aftershocks (abrupt drops of the held stress) and every group of crossings.
#pragma once

#include <string>
#include <vector>

#include "core/rng.hpp"
#include "layer_stack/band.hpp"
#include "layer_stack/solvers.hpp"
#include "layer_stack/stack.hpp"

namespace layer_stack {

struct StopParams {
  double rate = 0.01;
  double drive_strain = 30.0;
  double wait = 2000.0;
  double event_gap = 5.0;
  double rest_rate = 1e-4;     //!< the stack is at rest when every slip rate is below this
  double aftershock_drop = 0.005;  //!< smallest abrupt stress drop counted as an aftershock
  int samples = 2000;
  int frames = 200;
  void validate(const std::string& prefix = "stack.") const;
};

//! One slip event after the stop: crossings closer than event_gap in time (events_*.csv), or one
//! aftershock: an abrupt drop of the held stress (aftershocks_*.csv; crossings counts those in it).
struct SlipEvent {
  double t_start = 0.0, t_end = 0.0;   //!< times since the stop
  int crossings = 0, layers = 0, first_layer = 0;
  double sigma_start = 0.0, sigma_end = 0.0;
  double drop = 0.0;                   //!< sigma_start - (lowest sampled sigma during the event, or sigma_end)
  double rate_before = 0.0;            //!< largest slip rate sampled in the event_gap before it
  double margin_before = 0.0;          //!< smallest static margin sampled in the event_gap before it
  double rate_max = 0.0;               //!< aftershocks: the largest slip rate sampled during the drop
  bool aftershock = false;             //!< crossings: inside an aftershock's drop
};

struct StopResult {
  bool frozen = false;
  double t_stop = 0.0;
  std::vector<double> t, sigma;               //!< samples over the wait (t since the stop)
  std::vector<double> frame_t;
  std::vector<std::vector<double>> profile;   //!< slip rates per frame over the wait
  std::vector<double> max_rate;               //!< largest |dx_i/dt| at each sample
  std::vector<double> margin;                 //!< static_margin at each sample
  SlipEvent relaxation;                       //!< the slips that run out the drive's motion (crossings, last time)
  double t_rest = -1.0;                       //!< first sample at rest (rates < rest_rate, margin > 1); -1: never
  std::vector<SlipEvent> events;              //!< aftershocks: abrupt stress drops after t_rest
  std::vector<SlipEvent> all_events;          //!< every group of crossings after the stop
  Band band_at_stop;                          //!< band of the last fifth of the drive
};

//! Static stability of the stack at t with its current wells and depths: the equilibrium stress
//! sigma_eq = (k0/N)(U - sum c_i) / (1 + (k0/N) sum 1/(2 G_i)) and min_i G_i Delta_i / |sigma_eq|.
//! Above 1 every layer holds sigma_eq inside its well; aging changes G and can bring it below 1.
double static_margin(const LayerStack& model, double t);

//! Drives at p.rate to strain p.drive_strain, stops the drive (gdot = 0, U held) and waits
//! p.wait with aging on (freeze = false) or with every clock stopped at the stop (freeze = true).
StopResult stop_protocol(const StackParams& stack, const SolverParams& solver, const StopParams& p,
                         double band_threshold, bool freeze, const core::RandomStream& root);

}  // namespace layer_stack
