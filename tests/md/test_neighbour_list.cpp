// tests/md/test_neighbour_list.cpp -- the neighbour list against brute force; the contact clocks.
#include "support.hpp"

// ---- neighbour list ---------------------------------------------------------------------------
// The list holds exactly the pairs within R_i + R_j + skin (brute force), at arbitrary offsets,
// after shearing, rebuilds and sorting.
TEST(NeighbourList, MatchesBruteForceAtAnyOffset) {
  core::set_threads(2);
  Particles p;
  LeesEdwardsBox box;
  liquid(300, 0.85, 9, 0.05, p, box);
  Params q;
  q.v0 = 0.0;
  q.min_distance_ratio = 0.0;
  for (double offset : {0.0, 0.37, -5.1, 11.9, 0.5 * box.lx - 1e-9}) {
    box.offset = offset;
    box.rate = 0.01;
    Engine e(q, log_aging(), p, box);
    for (int round = 0; round < 3; ++round) {
      const auto pairs = e.list_pairs();
      std::vector<std::pair<std::int32_t, std::int32_t>> ref;
      const auto& pp = e.particles();
      for (std::size_t i = 0; i < pp.size(); ++i)
        for (std::size_t j = i + 1; j < pp.size(); ++j) {
          double dx = pp.x[j] - pp.x[i], dy = pp.y[j] - pp.y[i];
          e.box().minimum_image(dx, dy);
          const double c = pp.radius[i] + pp.radius[j] + q.skin;
          if (dx * dx + dy * dy < c * c) ref.emplace_back(i, j);
        }
      if (round == 0) {
        EXPECT_EQ(pairs, ref) << "offset " << offset;
      } else {
        // between rebuilds the list is a superset of the contacts: every pair with d < S is in it
        for (std::size_t i = 0; i < pp.size(); ++i)
          for (std::size_t j = i + 1; j < pp.size(); ++j) {
            double dx = pp.x[j] - pp.x[i], dy = pp.y[j] - pp.y[i];
            e.box().minimum_image(dx, dy);
            const double c = pp.radius[i] + pp.radius[j];
            if (dx * dx + dy * dy < c * c) {
              EXPECT_TRUE(std::binary_search(pairs.begin(), pairs.end(), std::make_pair<std::int32_t, std::int32_t>(i, j)));
            }
          }
      }
      for (int s = 0; s < 300; ++s) e.step();
    }
    EXPECT_GT(e.rebuilds(), 1);
  }
}

// ---- contact clocks ----------------------------------------------------------------------------
// Ages checked against an independent brute-force tracker keyed by particle ids, every step,
// through many list rebuilds (small skin) and sortings, under shear.
TEST(ContactClocks, KeptAcrossRebuildsAndRestartedOnOpening) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.skin = 0.1;
  q.barostat = Barostat::normal;
  Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.02);
  std::map<std::pair<int, int>, double> ref;
  for (const auto& c : e.contacts()) ref[{c.i, c.j}] = c.age;
  int opened = 0, formed = 0;
  for (int s = 0; s < 700; ++s) {
    e.step();
    const auto& pp = e.particles();
    std::map<std::pair<int, int>, double> now;
    for (std::size_t i = 0; i < pp.size(); ++i)
      for (std::size_t j = 0; j < pp.size(); ++j) {
        if (pp.id[i] >= pp.id[j]) continue;
        double dx = pp.x[j] - pp.x[i], dy = pp.y[j] - pp.y[i];
        e.box().minimum_image(dx, dy);
        const double c = pp.radius[i] + pp.radius[j];
        if (dx * dx + dy * dy < c * c) {
          auto it = ref.find({pp.id[i], pp.id[j]});
          now[{pp.id[i], pp.id[j]}] = it == ref.end() ? (++formed, 0.0) : it->second + q.dt;
        }
      }
    opened += static_cast<int>(ref.size() + formed) - static_cast<int>(now.size());
    formed = 0;
    ref = now;
    const auto got = e.contacts();
    ASSERT_EQ(got.size(), ref.size()) << "step " << s;
    for (const auto& c : got) ASSERT_NEAR(c.age, (ref[{c.i, c.j}]), 1e-9) << "step " << s;
  }
  EXPECT_GT(e.rebuilds(), 5);
  EXPECT_GT(opened, 0);
}

TEST(ContactClocks, FrozenAgingKeepsAges) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.0);
  for (int s = 0; s < 100; ++s) e.step();
  auto a = e.aging();
  a.frozen = true;
  e.set_aging(a);
  const auto before = e.contacts();
  for (int s = 0; s < 100; ++s) e.step();
  const auto after = e.contacts();
  std::map<std::pair<int, int>, double> b;
  for (const auto& c : before) b[{c.i, c.j}] = c.age;
  int same = 0;
  for (const auto& c : after) {
    auto it = b.find({c.i, c.j});
    if (it != b.end()) {
      EXPECT_EQ(c.age, it->second);
      ++same;
    }
  }
  EXPECT_GT(same, 100);
  EXPECT_NEAR(before.front().age, 100 * q.dt, 1e-9);
}

