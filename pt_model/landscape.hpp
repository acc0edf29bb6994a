// pt_model/landscape.hpp -- the endless random landscape and one aging PT interface on it.
//
// Wells are laid end to end: well k spans [left_k, right_k], right_k = left_{k+1}, width
// Delta_k = right_k - left_k uniform in [delta_min, delta_max], centre c_k. Well 0 is centred
// at x = 0. Wells are drawn lazily from a seeded core::RandomStream (k >= 0 from split(1),
// k < 0 from split(2)), so the landscape is fixed by the stream whatever order wells are visited
// in; wells far behind can be forgotten, so memory stays constant in the number of wells visited.
//
// Shape of well k with depth factor g = G(age):
//   parabolic:  V = g (x - c)^2,                    -dV/dx = -2 g (x - c),       max |force| = g Delta
//   cosine:     V = g U (1 - cos(2 pi (x - c)/Delta)), U = Delta^2 / (2 pi^2),
//               -dV/dx = -g (Delta/pi) sin(2 pi (x - c)/Delta),                  max |force| = g Delta / pi
//
// Interface = landscape + the current well + its aging clock: the reusable element of tier 1
// (one per PT model) and tier 2 (one per layer of the stack).
#pragma once

#include <cstdint>
#include <deque>

#include "aging/aging.hpp"
#include "core/rng.hpp"
#include "pt_model/params.hpp"

namespace pt {

//! One well [left, right] of the landscape.
struct Well {
  double left = 0.0;
  double right = 0.0;
  double centre() const { return 0.5 * (left + right); }
  double width() const { return right - left; }
};

class Landscape {
 public:
  //! Well 0 is centred at x = 0; `stream` fixes every width.
  Landscape(const LandscapeParams& params, const core::RandomStream& stream);

  //! Well k (drawn on first use). Throws core::Error if k was forgotten.
  const Well& well(std::int64_t k);
  //! Drops the wells with index < k (they can no longer be visited).
  void forget_before(std::int64_t k);
  //! Number of wells held in memory.
  std::size_t stored() const { return wells_.size(); }
  const LandscapeParams& params() const { return params_; }

  //! -dV/dx of `w` at x with depth factor g (see the header for both shapes).
  double force(const Well& w, double x, double g) const;
  //! d^2V/dx^2 of `w` at x with depth factor g.
  double curvature(const Well& w, double x, double g) const;
  //! V of `w` at x with depth factor g.
  double potential(const Well& w, double x, double g) const;
  //! Largest restoring force of `w`: g Delta (parabolic) or g Delta / pi (cosine).
  double max_force(const Well& w, double g) const;

 private:
  LandscapeParams params_;
  core::RandomStream right_, left_;
  std::deque<Well> wells_;
  std::int64_t first_ = 0;      // index of wells_.front()
  bool forgot_ = false;
};

//! One aging PT interface: a landscape, the well the coordinate x is in, and the time the
//! well was entered. G = G(age), age = t - t_entry (0 when aging is frozen: G stays G(0)).
class Interface {
 public:
  //! `keep` wells behind the current one stay in memory (backward crossings within them work).
  Interface(const LandscapeParams& landscape, const aging::Aging& aging,
            const core::RandomStream& stream, std::int64_t keep = 64);

  const Well& well() const { return well_; }
  std::int64_t index() const { return index_; }
  double t_entry() const { return t_entry_; }
  //! Age of the current well at time t.
  double age(double t) const { return aging_.frozen ? 0.0 : t - t_entry_; }
  //! G(age) at time t.
  double g(double t) const { return aging_.value(age(t)); }
  //! -dV/dx at (t, x) in the current well.
  double force(double t, double x) const { return land_.force(well_, x, g(t)); }
  //! d^2V/dx^2 at (t, x).
  double curvature(double t, double x) const { return land_.curvature(well_, x, g(t)); }
  //! V(x, t).
  double potential(double t, double x) const { return land_.potential(well_, x, g(t)); }
  //! dV/dt at fixed x: G'(age) times the shape (0 when frozen).
  double potential_rate(double t, double x) const;
  //! Root functions of the well edges: r[0] = x - right (crossing upward: exit right),
  //! r[1] = x - left (crossing downward: exit left).
  void edge_roots(double x, double* r) const {
    r[0] = x - well_.right;
    r[1] = x - well_.left;
  }
  //! Enters the next (+1) or previous (-1) well at time t: the aging clock restarts.
  void enter(int direction, double t);
  //! Sets the current well and its entry time (for a start inside well k).
  void place(std::int64_t k, double t_entry);
  //! Number of wells entered so far.
  std::int64_t crossings() const { return crossings_; }

  Landscape& landscape() { return land_; }
  const Landscape& landscape() const { return land_; }
  const aging::Aging& aging() const { return aging_; }

 private:
  Landscape land_;
  aging::Aging aging_;
  std::int64_t keep_;
  std::int64_t index_ = 0;
  Well well_;
  double t_entry_ = 0.0;
  std::int64_t crossings_ = 0;
};

}  // namespace pt
