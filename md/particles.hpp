// md/particles.hpp -- the disks, in structure-of-arrays form.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace md {

//! Particles in structure-of-arrays form. Positions lie in [0, lx) x [0, ly).
struct Particles {
  std::vector<double> x, y, vx, vy, fx, fy, radius;
  std::vector<std::int32_t> id;      //!< original index (stable across sorting)
  std::vector<std::uint8_t> tracer;  //!< 1 for tracer particles
  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
};

}  // namespace md
