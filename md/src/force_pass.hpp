// md/src/force_pass.hpp -- one force pass: its arguments, per-block sums and thread split.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "md/engine.hpp"
#include "md/src/internal.hpp"
#include "md/src/kernel.hpp"
#include "md/src/team.hpp"

namespace md {

// One force pass, split so that step() can run it inside the parallel region of the drift:
// begin_forces (serial: arguments and the per-block sums), run_forces (called by every thread of
// an enclosing parallel region: orphaned worksharing loops), end_forces (serial: the
// block-ordered reduction into obs_).
struct Engine::ForcePass {
  ForceArgs a;
  AgingTerm term = AgingTerm::law;  // the kernel variant
  std::vector<BlockSums> sums;
  std::size_t n = 0, nb = 0;
  double half = 0.0, rate = 0.0, hly = 0.0;
  bool kick = false, stress = true;
  bool ahead = false;  // the gather loop also drifts the next step (no barostat)
  int nt = 1;          // the team the region is asked for
  // thread t of a team of nt owns the blocks [bounds[t], bounds[t + 1]) in every per-particle
  // loop of the pass (the even split, or the balanced one of run(): any split, the same bits)
  std::vector<std::size_t> bounds;
  Balance* balance = nullptr;  // run()'s: each thread adds its busy time to it
  // thread t's blocks (the even split if OpenMP gave the region another number of threads)
  std::pair<std::size_t, std::size_t> range(int t, int team) const {
    if (team == nt) return {bounds[t], bounds[t + 1]};
    return block_range(nb, t, team);
  }
  // per block, for a team of nt and n >= scatter_threshold(): 1 if every entry naming its
  // particles is owned in the same thread's range (block_min_owner_ >= the range's first
  // particle, the blocks gathered before the wait): the pair pass sums their pair forces
  std::vector<std::uint8_t> scatter;  // empty below the threshold
  Drift next;          // that drift (the cell after the next step's offset advance)
  Drift::Arrays now, to;  // the particles' arrays, and where the drift ahead writes
};


}  // namespace md
