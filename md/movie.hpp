// md/movie.hpp -- which snapshots of an `md shear` run become the frames of `md movie`, and the
// movie's [movie] keys. The frames themselves are drawn by plots/md_movie.py and encoded by ffmpeg.
#pragma once

#include <cstddef>
#include <vector>

namespace md {

struct MovieSpec {
  int every = 1;          //!< every k-th snapshot (the last one always kept)
  int fps = 10;           //!< frames per second of the mp4
  int max_frames = 300;   //!< at most this many frames, evenly thinned (0: no cap)
  double color_max = 0.0; //!< top of the G_tot colour scale (0: the largest G_tot of the frames)
  int width = 1000;       //!< frame width in pixels (rounded up to even), the height follows L_y / L_x
  void validate() const;
};

//! The indices of the snapshots (0 .. count-1) that become frames: 0, every, 2 every, ... and
//! count-1; if more than max_frames (> 0), max_frames of them evenly spaced, first and last kept.
std::vector<std::size_t> movie_frames(std::size_t count, int every, int max_frames);

}  // namespace md
