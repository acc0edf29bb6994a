// md/src/io.cpp -- extended XYZ, LAMMPS data and checkpoint files.
#include "md/io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"

namespace md {

namespace {

std::string f17(double v) { return core::format_double(v); }

std::vector<std::size_t> by_id(const Particles& p) {
  std::vector<std::size_t> o(p.size());
  std::iota(o.begin(), o.end(), 0);
  std::sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  return o;
}

constexpr char kMagic[8] = {'A', 'G', 'S', 'H', 'M', 'D', 'C', 'K'};
constexpr std::uint32_t kVersion = 1;

std::uint64_t fnv1a(const char* d, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(d[i]);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

void write_xyz(std::ostream& out, const Particles& p, const LeesEdwardsBox& box, double time,
               std::int64_t step, double strain, const std::vector<double>& g_tot) {
  out << p.size() << "\n";
  out << "Lattice=\"" << f17(box.lx) << " 0 0 " << f17(box.offset) << " " << f17(box.ly)
      << " 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:g_tot:R:1:tracer:I:1:id:I:1"
      << " pbc=\"T T F\" Time=" << f17(time) << " Step=" << step << " Strain=" << f17(strain)
      << " Rate=" << f17(box.rate) << "\n";
  for (std::size_t i : by_id(p)) {
    out << "D " << f17(p.x[i]) << " " << f17(p.y[i]) << " 0 " << f17(p.radius[i]) << " "
        << f17(p.vx[i]) << " " << f17(p.vy[i]) << " 0 " << f17(g_tot.empty() ? 0.0 : g_tot[i]) << " "
        << int(p.tracer[i]) << " " << p.id[i] << "\n";
  }
}

void write_xyz(std::ostream& out, const Engine& e) {
  const Analysis a = e.analyze(true);
  write_xyz(out, e.particles(), e.box(), e.time(), e.step_count(), e.strain(), a.g_tot);
}

namespace {

// value of key=... in the comment line (quoted or bare)
bool comment_value(const std::string& line, const std::string& key, std::string& val) {
  std::size_t pos = 0;
  while ((pos = line.find(key + "=", pos)) != std::string::npos) {
    if (pos == 0 || line[pos - 1] == ' ') break;
    pos += 1;
  }
  if (pos == std::string::npos) return false;
  std::size_t b = pos + key.size() + 1;
  if (b < line.size() && line[b] == '"') {
    const std::size_t e = line.find('"', b + 1);
    if (e == std::string::npos) return false;
    val = line.substr(b + 1, e - b - 1);
  } else {
    const std::size_t e = line.find(' ', b);
    val = line.substr(b, e == std::string::npos ? std::string::npos : e - b);
  }
  return true;
}

}  // namespace

Snapshot read_xyz(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw core::Error("cannot open snapshot " + path.string());
  const std::string where = path.string();
  std::string line;
  if (!std::getline(in, line)) throw core::Error(where + ": empty file");
  std::size_t n = 0;
  try {
    n = std::stoul(line);
  } catch (...) {
    throw core::Error(where + ": line 1 is not a particle count");
  }
  std::string comment;
  if (!std::getline(in, comment)) throw core::Error(where + ": missing comment line");
  Snapshot s;
  std::string v;
  if (!comment_value(comment, "Lattice", v)) throw core::Error(where + ": no Lattice= in line 2");
  {
    std::istringstream ls(v);
    double a[9];
    for (double& q : a)
      if (!(ls >> q)) throw core::Error(where + ": Lattice needs 9 numbers");
    if (a[1] != 0.0 || a[4] <= 0.0 || a[0] <= 0.0)
      throw core::Error(where + ": Lattice must be \"Lx 0 0 delta Ly 0 0 0 1\"");
    s.box.lx = a[0];
    s.box.offset = a[3];
    s.box.ly = a[4];
  }
  if (comment_value(comment, "Time", v)) s.time = std::stod(v);
  if (comment_value(comment, "Strain", v)) s.strain = std::stod(v);
  if (comment_value(comment, "Step", v)) s.step = std::stoll(v);
  if (comment_value(comment, "Rate", v)) s.box.rate = std::stod(v);
  if (!comment_value(comment, "Properties", v)) throw core::Error(where + ": no Properties= in line 2");
  // column layout
  struct Col {
    std::string name;
    char type;
    int count;
    int first;
  };
  std::vector<Col> cols;
  {
    std::vector<std::string> parts;
    std::stringstream ps(v);
    std::string t;
    while (std::getline(ps, t, ':')) parts.push_back(t);
    if (parts.size() % 3) throw core::Error(where + ": malformed Properties=");
    int first = 0;
    for (std::size_t k = 0; k < parts.size(); k += 3) {
      const int c = std::stoi(parts[k + 2]);
      cols.push_back({parts[k], parts[k + 1].empty() ? 'R' : parts[k + 1][0], c, first});
      first += c;
    }
  }
  auto find = [&](const std::string& name) -> const Col* {
    for (const auto& c : cols)
      if (c.name == name) return &c;
    return nullptr;
  };
  const Col* pos = find("pos");
  const Col* rad = find("radius");
  if (!pos || !rad) throw core::Error(where + ": Properties must include pos and radius");
  const Col* vel = find("velo");
  const Col* gt = find("g_tot");
  const Col* tr = find("tracer");
  const Col* id = find("id");
  Particles& p = s.particles;
  p.resize(n);
  s.g_tot.assign(n, 0.0);
  std::vector<std::string> f;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::getline(in, line))
      throw core::Error(where + ": truncated, " + std::to_string(i) + " of " + std::to_string(n) +
                        " particles");
    f.clear();
    std::istringstream ls(line);
    std::string t;
    while (ls >> t) f.push_back(t);
    const int need = cols.back().first + cols.back().count;
    if (static_cast<int>(f.size()) < need)
      throw core::Error(where + ":" + std::to_string(i + 3) + ": expected " + std::to_string(need) +
                        " fields");
    try {
      p.x[i] = std::stod(f[pos->first]);
      p.y[i] = std::stod(f[pos->first + 1]);
      p.radius[i] = std::stod(f[rad->first]);
      if (vel) p.vx[i] = std::stod(f[vel->first]), p.vy[i] = std::stod(f[vel->first + 1]);
      if (gt) s.g_tot[i] = std::stod(f[gt->first]);
      if (tr) p.tracer[i] = static_cast<std::uint8_t>(std::stoi(f[tr->first]) != 0);
      if (id) p.id[i] = std::stoi(f[id->first]);
    } catch (...) {
      throw core::Error(where + ":" + std::to_string(i + 3) + ": not a number");
    }
    if (!(p.radius[i] > 0.0)) throw core::Error(where + ":" + std::to_string(i + 3) + ": radius must be > 0");
  }
  // sort by id, ids must be 0..n-1
  std::vector<std::size_t> o = by_id(p);
  Particles q;
  q.resize(n);
  std::vector<double> g(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = o[k];
    if (p.id[i] != static_cast<std::int32_t>(k)) throw core::Error(where + ": ids must be 0 .. N-1");
    q.x[k] = p.x[i], q.y[k] = p.y[i], q.vx[k] = p.vx[i], q.vy[k] = p.vy[i];
    q.radius[k] = p.radius[i], q.tracer[k] = p.tracer[i], q.id[k] = p.id[i];
    g[k] = s.g_tot[i];
  }
  s.particles = std::move(q);
  s.g_tot = std::move(g);
  return s;
}

void write_lammps_data(std::ostream& out, const Particles& p, const LeesEdwardsBox& box) {
  out << "LAMMPS data file from agingshear (2D soft disks; Lees-Edwards offset as xy tilt)\n\n";
  out << p.size() << " atoms\n1 atom types\n\n";
  out << "0 " << f17(box.lx) << " xlo xhi\n0 " << f17(box.ly) << " ylo yhi\n-0.5 0.5 zlo zhi\n";
  out << f17(box.offset) << " 0 0 xy xz yz\n\nAtoms # sphere\n\n";
  const auto o = by_id(p);
  for (std::size_t i : o) {
    // inside the tilted cell: x in [delta y/Ly, delta y/Ly + Lx)
    const double lo = box.offset * p.y[i] / box.ly;
    double x = p.x[i];
    while (x < lo) x += box.lx;
    while (x >= lo + box.lx) x -= box.lx;
    out << p.id[i] + 1 << " 1 " << f17(2.0 * p.radius[i]) << " 1 " << f17(x) << " " << f17(p.y[i])
        << " 0\n";
  }
  out << "\nVelocities\n\n";
  for (std::size_t i : o)
    out << p.id[i] + 1 << " " << f17(p.vx[i]) << " " << f17(p.vy[i]) << " 0 0 0 0\n";
}

void write_checkpoint(const std::filesystem::path& path, const std::string& meta,
                      const std::string& state) {
  std::string buf(kMagic, 8);
  auto put = [&](auto v) { buf.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(kVersion);
  put(std::uint32_t{0});
  put(static_cast<std::uint64_t>(meta.size()));
  put(static_cast<std::uint64_t>(state.size()));
  buf += meta;
  buf += state;
  put(fnv1a(buf.data(), buf.size()));
  core::AtomicFile f(path, true);
  f.stream().write(buf.data(), static_cast<std::streamsize>(buf.size()));
  f.commit();
}

bool is_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char m[8] = {};
  in.read(m, 8);
  return in && std::memcmp(m, kMagic, 8) == 0;
}

CheckpointData read_checkpoint(const std::filesystem::path& path) {
  const std::string where = "checkpoint " + path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::Error("cannot open " + where);
  std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < 8 || std::memcmp(buf.data(), kMagic, 8) != 0)
    throw core::Error(where + " is not an agingshear MD checkpoint (bad magic)");
  constexpr std::size_t kHead = 8 + 4 + 4 + 8 + 8;
  if (buf.size() < kHead + 8)
    throw core::Error(where + " is truncated (" + std::to_string(buf.size()) + " bytes)");
  std::uint32_t version;
  std::uint64_t nmeta, nstate;
  std::memcpy(&version, buf.data() + 8, 4);
  std::memcpy(&nmeta, buf.data() + 16, 8);
  std::memcpy(&nstate, buf.data() + 24, 8);
  if (version != kVersion)
    throw core::Error(where + " has format version " + std::to_string(version) + "; this build reads version " +
                      std::to_string(kVersion));
  if (nmeta > buf.size() || nstate > buf.size() || kHead + nmeta + nstate + 8 != buf.size())
    throw core::Error(where + " is truncated or has trailing bytes (" + std::to_string(buf.size()) +
                      " bytes; header says " + std::to_string(kHead + nmeta + nstate + 8) + ")");
  std::uint64_t sum;
  std::memcpy(&sum, buf.data() + buf.size() - 8, 8);
  if (sum != fnv1a(buf.data(), buf.size() - 8))
    throw core::Error(where + " is corrupt (checksum mismatch); use an earlier checkpoint");
  return {buf.substr(kHead, nmeta), buf.substr(kHead + nmeta, nstate)};
}

}  // namespace md
