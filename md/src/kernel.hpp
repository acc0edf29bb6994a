// md/src/kernel.hpp -- the pair kernel and the drift: their argument types and entry points.
//
// The force pass (force_pass.cpp) calls force_range for each block of particles and the drift
// (drift.cpp) for the first half of velocity Verlet; both are compiled for AVX-512, AVX2 and
// plain x86-64 (runtime dispatch) with the same IEEE results (no FMA contraction, no
// reassociation).
#pragma once

#include <cstddef>
#include <cstdint>

#include "aging/aging.hpp"
#include "md/box.hpp"
#include "md/evaluators.hpp"

namespace md {

struct BlockSums {
  double ixx = 0, ixy = 0, iyx = 0, iyy = 0;  // interaction: sum f_a d_b (full list: twice)
  double dxx = 0, dxy = 0, dyx = 0, dyy = 0;  // dissipative
  double kxx = 0, kxy = 0, kyy = 0, ke = 0;   // kinetic (second half kick)
  double min_ratio2 = 1.0;  // 0 if a contact has d < md.min_distance_ratio S, else 1
  std::int64_t contacts = 0;  // full list: twice
  double move2 = 0, disp2 = 0;              // the maxima of Drift over the block: this step's
  double ahead_move2 = 0, ahead_disp2 = 0;  // drift, and the next step's when done ahead
  char pad[64];
};

// The first half of velocity Verlet (drift_in_place, drift_into below), per particle: half kick,
// drift, affine scaling (sx, sy: the barostat's), wrap into the cell after this step's offset
// advance; the reference point is advected with the affine flow and shifted with the particle.
// Reads `from`, writes `to` (the same arrays for the drift in place, the DriftAhead arrays for
// the drift done ahead). move2 and disp2 keep the largest |v dt|^2 (+inf for a NaN) and the
// largest non-affine displacement^2 since the list build, for the move check and the rebuild
// test.
struct Drift {
  struct Arrays {
    double *x, *y, *vx, *vy, *refx, *refy;
  };
  double dt, half, sx, sy, rdt, hly;
  LeesEdwardsBox box;
};

struct ForceArgs {
  const double *x, *y, *vx, *vy, *r;
  double *fx, *fy;
  const std::int32_t *start, *nbr;
  double* formed;
  double *pfx, *pfy;  // per entry: the pair force on i from j (0 when not in contact)
  double *accx, *accy;  // per particle of a scatter block: the sum of the pair forces naming it
  const std::uint8_t* scatter;  // per block: 1 if the pair forces naming its particles are summed
                                // into accx/accy by the pair pass, 0 if stored per entry (pfx/pfy)
  LeesEdwardsBox box;
  double c, drag, v0, alpha, clock;
  const aging::Aging* aging;
  double g_const;  // G when the law is constant
  aging::Logarithmic log_law;  // the logarithmic law, evaluated in the pair kernel with md::fast_log
  double log_tau0;
  double lim2;  // (md.min_distance_ratio)^2: contacts below it are flagged
};

// The force pass works on batches of particles whose list entries (contiguous in the CSR list)
// fit a buffer. Pass A, element-wise over the batch's entries and free of branches (so it
// vectorises; compiled for AVX-512 (x86-64-v4) or AVX2 where the CPU has them, with the same
// IEEE results as the SSE2 clone: no FMA contraction (-ffp-contract=off), no reassociation): minimum-image separation across the sheared
// boundary, contact test d < S, the repulsion's radial factor, the dashpot with the image
// velocity, the contact clocks (formed / opened), the pair force of each entry (0 when not in
// contact; with a constant G the aging attraction included), the per-entry stress terms and
// their sums in kLanes fixed partial sums. Then, in list order (so sums depend on nothing but the
// state): the aging attraction of the other laws in its blend zone (the logarithmic law through
// log_zone's vectorised G), and the per-particle sums.
inline constexpr int kBuf = 512;
//! The per-entry terms the kernel sums over a batch (EntryBuffer::t, the kernel's sums).
enum Slot : int {
  kIntXX, kIntXY, kIntYY,              //!< interaction stress f_a d_b (xy = yx: central)
  kDissXX, kDissXY, kDissYX, kDissYY,  //!< dissipative stress
  kNotTooClose,                        //!< 0 for a contact below md.min_distance_ratio, else 1 (a minimum)
  kTouch,                              //!< 1 for a contact (their count)
  kSlots
};
inline constexpr int kLanes = 4;  // explicit partial sums: the order is fixed by the source, not the ISA

struct EntryBuffer {
  alignas(64) double dx[kBuf], dy[kBuf], pb[kBuf];
  alignas(64) double age[kBuf], gv[kBuf];  // the logarithmic law: ages, then G of the blend zone
  alignas(64) std::int32_t zone[kBuf];     // entries in the blend zone (pb != 0), in order
  alignas(64) double t[kSlots][kBuf];  // stress terms per entry: int xx, xy, yy; diss xx, xy, yx, yy;
                                  // 0 for a contact below md.min_distance_ratio (1 otherwise),
                                  // for the overlap check; 1 for a contact (their count)
  alignas(64) std::int32_t own[kBuf];
  alignas(64) double fx[kBuf], fy[kBuf];  // the batch's pair forces
};


// What the pair kernel reads of the cell and the model, hoisted out of its loop.
struct Geometry {
  double lx, ly, hlx, hly, off, jump;  // the cell: sides, half sides, offset, velocity jump
  double c;                            // the dashpot's C
  AgingWell well;                      // V0 and alpha of the aging well
  double lim2;                         // (md.min_distance_ratio)^2
  double g_const;                      // AgingTerm::constant: G
  aging::Logarithmic log_law;          // AgingTerm::logarithmic: the law ...
  double log_tau0;                     // ... and md::fast_log(tau0), so that G(0) = g0 exactly
};

#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__GNUC__) && !defined(__clang__)
//! The blend zone's indices and G for AVX-512 CPUs (pair_kernel_avx512.cpp); see log_zone.
int log_zone_v4(int m, const Geometry& g, EntryBuffer& __restrict B);
#endif

//! The aging term the pair kernel evaluates (one instantiation each).
enum class AgingTerm : int {
  none = 0,         //!< no attraction (V0 = 0 or G = 0): the blend factor is not computed
  constant = 1,     //!< constant G, added for every entry without a branch
  law = 2,          //!< any law, G evaluated entry by entry in the blend zone
  logarithmic = 3,  //!< the logarithmic law, G vectorised by md::fast_log in the blend zone
};

//! The pair pass over the particles [i0, i1) (see pair_kernel.cpp): pair forces, contact
//! clocks, per-particle sums, the block's stress and contact sums into s.
using ForceRangeFn = void (*)(const ForceArgs& a, std::size_t i0, std::size_t i1, BlockSums& s,
                              EntryBuffer& B);
//! The kernel for an aging term, with or without the stress sums, with or without the scatter.
ForceRangeFn force_range_for(AgingTerm term, bool stress, bool scatter);

//! The drift (see Drift) of the particles [i0, i1) in place; move2, disp2: running maxima.
void drift_in_place(std::size_t i0, std::size_t i1, const Drift& d, const double* __restrict fx,
                    const double* __restrict fy, const Drift::Arrays& a, double& move2, double& disp2);
//! The same, reading `from` and writing `to` (the drift done ahead of the next step).
void drift_into(std::size_t i0, std::size_t i1, const Drift& d, const double* __restrict fx,
                const double* __restrict fy, const Drift::Arrays& from, const Drift::Arrays& to,
                double& move2, double& disp2);

}  // namespace md
