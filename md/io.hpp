// md/io.hpp -- files of the MD tier: extended XYZ snapshots, LAMMPS data files, checkpoints.
//
// Extended XYZ (OVITO, ASE): line 1 the count; line 2
//   Lattice="Lx 0 0 delta Ly 0 0 0 1" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:g_tot:R:1:tracer:I:1:id:I:1
//   pbc="T T F" Time=t Step=n Strain=gamma Rate=gdot
// i.e. the Lees-Edwards offset delta as the tilt of the second cell vector; then one line per
// particle (sorted by id), z = 0, numbers with 17 significant digits (read back exactly).
//
// LAMMPS data file: atom_style sphere (id type diameter density x y z), triclinic cell with
// xy = delta, positions inside the tilted cell, a Velocities section (id vx vy vz wx wy wz).
//
// Checkpoint (binary, version 1): "AGSHMDCK" | u32 version | u32 0 | u64 meta bytes |
// u64 state bytes | meta | state | u64 FNV-1a of everything before it. Written atomically
// (temporary file, then rename). A wrong magic, version, length or checksum is refused.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "md/engine.hpp"

namespace md {

//! A configuration read from a snapshot or packing file.
struct Snapshot {
  Particles particles;  //!< sorted by id
  LeesEdwardsBox box;
  double time = 0.0, strain = 0.0;
  std::int64_t step = 0;
  std::vector<double> g_tot;
};

//! Writes an extended XYZ frame of the engine's state (G_tot per particle included).
void write_xyz(std::ostream& out, const Engine& e);
//! Writes an extended XYZ frame of a configuration (g_tot may be empty: zeros).
void write_xyz(std::ostream& out, const Particles& p, const LeesEdwardsBox& box, double time,
               std::int64_t step, double strain, const std::vector<double>& g_tot);
//! Reads the first frame of an extended XYZ file written by write_xyz (or a compatible one
//! with at least pos and radius). Throws core::Error naming the file and line on bad input.
Snapshot read_xyz(const std::filesystem::path& path);

//! Writes a LAMMPS data file (atom_style sphere, triclinic with xy = offset).
void write_lammps_data(std::ostream& out, const Particles& p, const LeesEdwardsBox& box);

//! Writes a checkpoint atomically: `meta` (free text, e.g. the resolved configuration) and the
//! engine state.
void write_checkpoint(const std::filesystem::path& path, const std::string& meta,
                      const std::string& state);
struct CheckpointData {
  std::string meta, state;
};
//! Reads and verifies a checkpoint; throws core::Error ("corrupt", "truncated", "not a
//! checkpoint", "version") naming the file.
CheckpointData read_checkpoint(const std::filesystem::path& path);
//! True when the file starts with the checkpoint magic.
bool is_checkpoint(const std::filesystem::path& path);

}  // namespace md
