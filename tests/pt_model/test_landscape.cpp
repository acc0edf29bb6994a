// tests/pt_model/test_landscape.cpp -- the random landscape and the interface that walks it.
#include "support.hpp"

TEST(Landscape, WidthsInRangeDeterministicAndMemoryBounded) {
  LandscapeParams lp;
  Landscape a(lp, core::RandomStream(3)), b(lp, core::RandomStream(3));
  EXPECT_DOUBLE_EQ(a.well(0).centre(), 0.0);
  for (int k = 0; k < 1000; ++k) {
    const Well& w = a.well(k);
    EXPECT_GE(w.width(), lp.delta_min);
    EXPECT_LE(w.width(), lp.delta_max);
    if (k > 0) {
      EXPECT_EQ(w.left, a.well(k - 1).right);
    }
  }
  // visiting order does not change the wells: b draws well 500 first
  EXPECT_EQ(b.well(500).left, a.well(500).left);
  EXPECT_EQ(b.well(-3).width(), a.well(-3).width());
  Interface I(lp, aging::Aging{}, core::RandomStream(3));
  for (int k = 0; k < 100000; ++k) I.enter(+1, double(k));
  EXPECT_LT(I.landscape().stored(), 300u);
  EXPECT_EQ(I.well().left, a.well(100000).left);
}
