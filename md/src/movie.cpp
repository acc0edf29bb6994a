// md/src/movie.cpp -- see md/movie.hpp.
#include "md/movie.hpp"

#include <cmath>

#include "core/validate.hpp"

namespace md {

void MovieSpec::validate() const {
  core::require(every >= 1, "movie.every", double(every), "must be >= 1");
  core::require(fps >= 1 && fps <= 120, "movie.fps", double(fps), "must be in 1 .. 120");
  core::require(max_frames >= 0, "movie.max_frames", double(max_frames), "must be >= 0 (0: no cap)");
  core::require(std::isfinite(color_max) && color_max >= 0.0, "movie.color_max", color_max,
                "must be >= 0 (0: from the data)");
  core::require(width >= 64 && width <= 4096, "movie.width", double(width), "must be in 64 .. 4096");
}

std::vector<std::size_t> movie_frames(std::size_t count, int every, int max_frames) {
  std::vector<std::size_t> all;
  if (count == 0) return all;
  for (std::size_t i = 0; i < count; i += std::size_t(every)) all.push_back(i);
  if (all.back() != count - 1) all.push_back(count - 1);
  if (max_frames <= 0 || all.size() <= std::size_t(max_frames)) return all;
  if (max_frames == 1) return {all.back()};
  std::vector<std::size_t> out;
  const double step = double(all.size() - 1) / double(max_frames - 1);
  for (int k = 0; k < max_frames; ++k) {
    const std::size_t j = std::size_t(std::llround(double(k) * step));
    if (out.empty() || all[j] != out.back()) out.push_back(all[j]);
  }
  return out;
}

}  // namespace md
