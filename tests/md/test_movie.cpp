// tests/md/test_movie.cpp -- md movie's choice of frames and its keys.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "md/movie.hpp"

TEST(Movie, FramesAreEveryKthSnapshotAndTheLast) {
  EXPECT_EQ(md::movie_frames(7, 1, 0), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(md::movie_frames(7, 3, 0), (std::vector<std::size_t>{0, 3, 6}));
  EXPECT_EQ(md::movie_frames(8, 3, 0), (std::vector<std::size_t>{0, 3, 6, 7}));  // the last kept
  EXPECT_TRUE(md::movie_frames(0, 1, 10).empty());
  EXPECT_EQ(md::movie_frames(1, 5, 10), (std::vector<std::size_t>{0}));
}

TEST(Movie, MaxFramesThinsEvenlyKeepingFirstAndLast) {
  const auto f = md::movie_frames(101, 1, 11);
  EXPECT_EQ(f, (std::vector<std::size_t>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100}));
  const auto g = md::movie_frames(1000, 2, 7);
  ASSERT_EQ(g.size(), 7u);
  EXPECT_EQ(g.front(), 0u);
  EXPECT_EQ(g.back(), 999u);
  EXPECT_EQ(md::movie_frames(10, 1, 1), (std::vector<std::size_t>{9}));
}

TEST(Movie, BadKeysAreRefusedByName) {
  md::MovieSpec s;
  EXPECT_NO_THROW(s.validate());
  auto refused = [](md::MovieSpec bad, const std::string& key) {
    try {
      bad.validate();
    } catch (const core::Error& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  md::MovieSpec a = s; a.every = 0;
  EXPECT_TRUE(refused(a, "movie.every"));
  md::MovieSpec b = s; b.fps = 0;
  EXPECT_TRUE(refused(b, "movie.fps"));
  md::MovieSpec c = s; c.max_frames = -1;
  EXPECT_TRUE(refused(c, "movie.max_frames"));
  md::MovieSpec d = s; d.color_max = -0.5;
  EXPECT_TRUE(refused(d, "movie.color_max"));
  md::MovieSpec e = s; e.width = 10;
  EXPECT_TRUE(refused(e, "movie.width"));
}
