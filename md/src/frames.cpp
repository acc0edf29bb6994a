// md/src/frames.cpp -- see md/frames.hpp.
#include "md/frames.hpp"

#include <cstring>
#include <fstream>
#include <iterator>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace md {

namespace {
constexpr char kMagic[8] = {'A', 'S', 'F', 'R', 'A', 'M', 'E', '1'};
constexpr std::size_t kHeader = 8 + 4;
constexpr std::size_t kFrameHead = 8 + 5 * 8;

template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}
}  // namespace

std::size_t frame_bytes(std::int32_t n) { return kFrameHead + 2 * 4 * std::size_t(n); }

std::size_t FrameFile::resume(const std::filesystem::path& earlier, std::int64_t last) {
  std::ifstream f(earlier, std::ios::binary);
  if (!f) return 0;
  const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (data.size() < kHeader || std::memcmp(data.data(), kMagic, 8) != 0)
    throw core::Error(earlier.string() + ": not a frames file");
  std::int32_t n = 0;
  std::memcpy(&n, data.data() + 8, 4);
  const std::size_t fb = frame_bytes(n);
  std::size_t kept = 0, at = kHeader;
  while (at + fb <= data.size()) {
    std::int64_t step = 0;
    std::memcpy(&step, data.data() + at, 8);
    if (step > last) break;
    at += fb, ++kept;
  }
  core::write_file_atomic(path_, data.substr(0, at));  // a partial last frame is dropped too
  n_ = n;
  started_ = true;
  return kept;
}

void FrameFile::add(const Engine& e) {
  const Particles& p = e.particles();
  const auto n = static_cast<std::int32_t>(p.size());
  if (n_ >= 0 && n != n_) throw core::Error(path_.string() + ": the number of disks changed");
  n_ = n;
  std::vector<float> x(p.size()), y(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) x[p.id[i]] = float(p.x[i]), y[p.id[i]] = float(p.y[i]);
  put(pending_, std::int64_t(e.step_count()));
  put(pending_, e.time());
  put(pending_, e.box().lx);
  put(pending_, e.box().ly);
  put(pending_, e.box().offset);
  put(pending_, e.strain());
  pending_.append(reinterpret_cast<const char*>(x.data()), x.size() * 4);
  pending_.append(reinterpret_cast<const char*>(y.data()), y.size() * 4);
}

void FrameFile::flush() {
  if (!started_) {
    if (n_ < 0) return;  // nothing yet
    std::string head(kMagic, 8);
    put(head, n_);
    core::write_file_atomic(path_, head + pending_);
    started_ = true;
  } else if (!pending_.empty()) {
    std::ofstream f(path_, std::ios::binary | std::ios::app);
    f.write(pending_.data(), std::streamsize(pending_.size()));
    if (!f) throw core::Error(path_.string() + ": cannot append");
  }
  pending_.clear();
}

}  // namespace md
