// md/ratemap.hpp -- the local strain rate on a grid from the snapshots of an `md shear` run
// (the paper's figures foto1 / foto2 and its footnote footnote3), after the fact.
//
// Each snapshot is binned once: disks by their wrapped position in [0, L_x) x [0, L_y) (x / L_x,
// y / L_y, with that snapshot's L_y), the sum of v_x and the count per cell. A window is the last
// snapshots of the run spanning a strain w (those with strain >= strain_last - w; at least 2);
// per cell the mean v_x over the window's snapshots, differenced along y column by column with
// md::local_rates (so the boundary row gets the Lees-Edwards jump gdot L_y, as in the flow
// curve). The y-profile over the whole run (after skip_strain) gives md::band_measures.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "md/flowcurve.hpp"
#include "md/io.hpp"
#include "md/protocols.hpp"

namespace md {

struct RateMapSpec {
  int bins_x = 50, bins_y = 50;                        //!< the grid (the paper's 50 x 50)
  std::vector<double> windows = {0.02, 0.06, 0.2, 0.6};  //!< strain windows, each the run's last
  double skip_strain = 0.0;                            //!< the profile uses snapshots with strain >= this
  double band_threshold = 0.5;                         //!< as md.band_threshold
  void validate() const;
};

//! One snapshot binned on the grid: cell c = ix + bins_x * iy.
struct BinnedSnapshot {
  std::int64_t step = 0;
  double time = 0.0, strain = 0.0, rate = 0.0, lx = 0.0, ly = 0.0, mean_diameter = 0.0;
  int nx = 0, ny = 0;
  std::vector<double> sum_vx, count;
};
BinnedSnapshot bin_snapshot(const Snapshot& s, int nx, int ny);
//! The same for a state held in memory (a running engine's).
BinnedSnapshot bin_state(const Particles& p, const LeesEdwardsBox& box, std::int64_t step, double time,
                         double strain, int nx, int ny);

//! The snapshot files (snap_<step>.xyz) of a run folder, by step.
std::vector<std::filesystem::path> snapshot_files(const std::filesystem::path& dir);

struct RateMap {
  double window = 0.0, strain_start = 0.0, strain_end = 0.0;
  std::size_t first = 0, count = 0;  //!< the snapshots used: snaps[first .. first + count)
  std::int64_t step_start = 0, step_end = 0;
  int nx = 0, ny = 0;
  double lx = 0.0, ly = 0.0;  //!< L_x, mean L_y over the window
  //! Per cell: the local rate between rows iy and iy + 1 (iy = ny - 1: the top row and the
  //! image of the bottom one), NaN where either cell saw no disk in the window.
  std::vector<double> rate;
  double uniformity = 1.0;  //!< participation (sum r+)^2 / (n sum r+^2) over the cells with a rate
  double cv = 0.0;          //!< coefficient of variation std(r) / mean(r) over those cells
  double mean_rate = 0.0;   //!< mean of r over those cells
  std::size_t empty = 0;    //!< cells without a rate
};

//! The index of the first snapshot of the window of strain `window` (the last ones spanning it);
//! throws core::Error naming ratemap.windows if the snapshots span less or fewer than 2 fall in it.
std::size_t window_first(const std::vector<BinnedSnapshot>& snaps, double window);
RateMap rate_map(const std::vector<BinnedSnapshot>& snaps, std::size_t first, double window);

struct RateProfile {
  std::size_t first = 0, count = 0;
  double ly = 0.0;
  std::vector<double> u, local;  //!< mean v_x per row, local rates between rows
  BandMeasures band;
};
//! The y-profile (ny rows) over the snapshots with strain >= skip_strain; throws core::Error
//! naming ratemap.skip_strain if there are none.
RateProfile rate_profile(const std::vector<BinnedSnapshot>& snaps, double skip_strain, double threshold);

//! The row boundaries of a profile (local[k]: the rate between rows k and k+1, at y = (k+1) h,
//! h = L_y / n) that slide: local[k] > threshold * gdot (those band_measures counts), 1 each.
std::vector<std::uint8_t> sliding_rows(const std::vector<double>& local, double rate, double threshold);
//! Of those, the one connected run (periodic in y) that holds the fastest boundary: the band
//! itself, without the isolated rows whose mean rate passes the threshold by noise.
std::vector<std::uint8_t> band_core(const std::vector<double>& local, double rate, double threshold);

//! The age of the band against the rest in one snapshot: disk i is assigned to the nearest row
//! boundary, k = round(y_i / h) - 1 mod n, and is inside when rows[k] is 1 (rows from
//! sliding_rows or band_core). The means are NaN where a side has no disk.
struct BandAge {
  std::size_t inside = 0, outside = 0;  //!< disks inside the band, outside
  double g_inside = 0.0, g_outside = 0.0;  //!< mean G_tot of each (NaN when empty)
  double ratio = 0.0;                      //!< g_inside / g_outside (NaN when undefined)
  std::vector<std::uint8_t> in_band;       //!< per disk (in the snapshot's order): 1 inside
};
BandAge band_age(const Snapshot& s, const std::vector<std::uint8_t>& rows);

//! A map as CSV (`ix,iy,x,y,rate,rate_over_gdot`, one row per cell; x at the cell's centre, y at
//! the boundary between rows iy and iy + 1).
void write_rate_map(const std::filesystem::path& path, const RateMap& m, double gdot);

//! Rate maps live, during a run (no snapshots): every sample is binned as a snapshot would be,
//! and each time the samples span `window` of strain their map (md::rate_map) goes to `done`;
//! the window's last sample is also the next one's first, as in the windows after the fact.
//! Memory: the current window's binned samples.
class LiveRateMaps : public ShearObserver {
 public:
  LiveRateMaps(int nx, int ny, double window, std::function<void(const RateMap&)> done);
  void sample(const Engine& e, const Analysis& a) override;

 private:
  int nx_, ny_;
  double window_;
  std::vector<BinnedSnapshot> snaps_;
  std::function<void(const RateMap&)> done_;
};

}  // namespace md
