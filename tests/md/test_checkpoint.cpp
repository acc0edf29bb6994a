// tests/md/test_checkpoint.cpp -- checkpoints, snapshot and LAMMPS files, memory.
#include "support.hpp"

// ---- checkpoints --------------------------------------------------------------------------------
TEST(Checkpoint, ResumeIsBitIdentical) {
  core::set_threads(2);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::normal;
  q.skin = 0.2;
  std::vector<double> full, resumed;
  {
    Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
    for (int s = 0; s < 1200; ++s) e.step(), full.push_back(e.last().interaction.xy), full.push_back(e.box().ly);
  }
  const auto path = std::filesystem::temp_directory_path() / "agingshear_test_md_ck.bin";
  {
    Engine e = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
    for (int s = 0; s < 537; ++s) e.step(), resumed.push_back(e.last().interaction.xy), resumed.push_back(e.box().ly);
    std::string st;
    e.save_state(st);
    write_checkpoint(path, "meta", st);
  }
  {
    core::set_threads(1);
    const auto ck = read_checkpoint(path);
    EXPECT_EQ(ck.meta, "meta");
    Engine e = Engine::load_state(ck.state, log_aging());
    for (int s = 537; s < 1200; ++s) e.step(), resumed.push_back(e.last().interaction.xy), resumed.push_back(e.box().ly);
  }
  ASSERT_EQ(full.size(), resumed.size());
  for (std::size_t k = 0; k < full.size(); ++k) ASSERT_EQ(full[k], resumed[k]) << k;

  // corrupt and truncated files are refused with a clear message
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& b) { std::ofstream(path, std::ios::binary) << b; };
  std::string bad = bytes;
  bad[bad.size() / 2] ^= 0x10;
  write(bad);
  try {
    read_checkpoint(path);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
  write(bytes.substr(0, bytes.size() - 100));
  try {
    read_checkpoint(path);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  write("not a checkpoint");
  EXPECT_THROW(read_checkpoint(path), core::Error);
  std::filesystem::remove(path);
}

// ---- files ----------------------------------------------------------------------------------------
TEST(Files, XyzRoundTripAndLammpsExport) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Engine e = start_shear(pk.p, pk.box, Params{}, log_aging(), 0.01);
  for (int s = 0; s < 300; ++s) e.step();
  const auto path = std::filesystem::temp_directory_path() / "agingshear_test_md.xyz";
  {
    std::ofstream out(path);
    write_xyz(out, e);
  }
  const Snapshot s = read_xyz(path);
  EXPECT_EQ(s.box.lx, e.box().lx);
  EXPECT_EQ(s.box.ly, e.box().ly);
  EXPECT_EQ(s.box.offset, e.box().offset);
  const auto& pp = e.particles();
  for (std::size_t k = 0; k < pp.size(); ++k) {
    const int i = pp.id[k];
    EXPECT_EQ(s.particles.x[i], pp.x[k]);
    EXPECT_EQ(s.particles.vy[i], pp.vy[k]);
    EXPECT_EQ(s.particles.radius[i], pp.radius[k]);
  }
  std::ostringstream lmp;
  write_lammps_data(lmp, pp, e.box());
  EXPECT_NE(lmp.str().find("xy xz yz"), std::string::npos);
  EXPECT_NE(lmp.str().find("Velocities"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Memory, UnderOneKibPerParticle) {
  const Packing& pk = packing200();
  Engine e(Params{}, log_aging(), pk.p, pk.box);
  EXPECT_LT(e.bytes_per_particle(), 1024.0);
}

// The engine inlines the logarithmic law; it must agree with aging::value (here through a
// bounded log with tau1 = 1e300, which takes the generic path) for aged contacts.
TEST(Checkpoint, StateBytesAreDeterministic) {
  core::set_threads(1);
  const Packing& pk = packing200();
  Params q;
  q.barostat = Barostat::normal;
  Engine a = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  Engine b = start_shear(pk.p, pk.box, q, log_aging(), 0.01);
  for (int s = 0; s < 50; ++s) a.step(), b.step();
  std::string sa, sb, sc;
  a.save_state(sa);
  b.save_state(sb);
  EXPECT_EQ(sa, sb);
  Engine::load_state(sa, log_aging()).save_state(sc);
  EXPECT_EQ(sa, sc);
  EXPECT_EQ(Engine::load_state(sa, log_aging()).params().barostat, Barostat::normal);
  std::string bad = sa;
  bad[6 * 8] = 7;  // the barostat field
  EXPECT_THROW(Engine::load_state(bad, log_aging()), core::Error);
}

