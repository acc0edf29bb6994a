// md/src/state_io.cpp -- the engine's binary state (checkpoints): save and load.
#include <cstring>

#include "md/src/internal.hpp"

namespace md {

// ---------------------------------------------------------------------------------------------
// State serialization: plain little-endian PODs and length-prefixed arrays.
namespace {

template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::string& s, const std::vector<T>& v) {
  put<std::uint64_t>(s, v.size());
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
struct Reader {
  const std::string& s;
  std::size_t pos = 0;
  template <class T>
  T get() {
    if (pos + sizeof(T) > s.size()) throw core::Error("md: checkpoint state is truncated");
    T v;
    std::memcpy(&v, s.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T>
  void get_vec(std::vector<T>& v, std::uint64_t expect = ~0ull) {
    const auto n = get<std::uint64_t>();
    if ((expect != ~0ull && n != expect) || n > (s.size() - pos) / sizeof(T))
      throw core::Error("md: checkpoint state is inconsistent (array length)");
    v.resize(n);
    std::memcpy(v.data(), s.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

}  // namespace

// Params field by field (a raw struct would carry its 4 padding bytes, whose content is
// indeterminate, so equal states could give different files). The layout is the one of the
// former raw write (the barostat as int32 followed by 4 zero bytes), so older checkpoints load.
namespace {
void put_params(std::string& out, const Params& p) {
  for (double v : {p.dt, p.damping, p.v0, p.alpha, p.skin, p.drag}) put(out, v);
  put(out, static_cast<std::int32_t>(p.barostat));
  put(out, std::uint32_t{0});
  for (double v : {p.pressure, p.barostat_tau, p.barostat_modulus, p.max_step_move, p.min_distance_ratio})
    put(out, v);
}
Params get_params(Reader& r) {
  Params p;
  for (double* v : {&p.dt, &p.damping, &p.v0, &p.alpha, &p.skin, &p.drag}) *v = r.get<double>();
  const auto b = r.get<std::int32_t>();
  r.get<std::uint32_t>();  // padding of the former raw layout (any value)
  if (b < 0 || b > static_cast<std::int32_t>(Barostat::isotropic))
    throw core::Error("md: checkpoint state is inconsistent (barostat " + std::to_string(b) + ")");
  p.barostat = static_cast<Barostat>(b);
  for (double* v : {&p.pressure, &p.barostat_tau, &p.barostat_modulus, &p.max_step_move, &p.min_distance_ratio})
    *v = r.get<double>();
  return p;
}
// max_kinetic is not in the state (a newer key; a resumed run takes it from its configuration).
static_assert(sizeof(Params) == 13 * sizeof(double), "Params changed: update put_params / get_params");
static_assert(sizeof(LeesEdwardsBox) == 4 * sizeof(double) && sizeof(StepObservables) == 15 * sizeof(double),
              "a raw-written state struct has padding or changed: write it field by field");
}  // namespace

void Engine::save_state(std::string& out) const {
  out.clear();
  put_params(out, params_);
  put(out, box_);
  put(out, time_), put(out, step_), put(out, strain_);
  put(out, strain_since_build_), put(out, log_scale_since_build_), put(out, list_cutoff_max_);
  put(out, rebuilds_);
  put(out, aging_clock_);
  put(out, obs_);
  put_vec(out, p_.x), put_vec(out, p_.y), put_vec(out, p_.vx), put_vec(out, p_.vy);
  put_vec(out, p_.fx), put_vec(out, p_.fy), put_vec(out, p_.radius), put_vec(out, p_.id);
  put_vec(out, p_.tracer);
  put_vec(out, refx_), put_vec(out, refy_);
  put_vec(out, nbr_start_), put_vec(out, nbr_), put_vec(out, formed_);
}

Engine Engine::load_state(const std::string& in, const aging::Aging& aging) {
  Engine e;
  e.aging_ = aging;
  Reader r{in};
  e.params_ = get_params(r);
  e.box_ = r.get<LeesEdwardsBox>();
  e.time_ = r.get<double>(), e.step_ = r.get<std::int64_t>(), e.strain_ = r.get<double>();
  e.strain_since_build_ = r.get<double>(), e.log_scale_since_build_ = r.get<double>();
  e.list_cutoff_max_ = r.get<double>();
  e.rebuilds_ = r.get<std::int64_t>();
  e.aging_clock_ = r.get<double>();
  e.obs_ = r.get<StepObservables>();
  r.get_vec(e.p_.x);
  const std::uint64_t n = e.p_.x.size();
  r.get_vec(e.p_.y, n), r.get_vec(e.p_.vx, n), r.get_vec(e.p_.vy, n), r.get_vec(e.p_.fx, n);
  r.get_vec(e.p_.fy, n), r.get_vec(e.p_.radius, n), r.get_vec(e.p_.id, n), r.get_vec(e.p_.tracer, n);
  r.get_vec(e.refx_, n), r.get_vec(e.refy_, n);
  r.get_vec(e.nbr_start_, n + 1), r.get_vec(e.nbr_), r.get_vec(e.formed_);
  if (r.pos != in.size()) throw core::Error("md: checkpoint state has trailing bytes");
  if (e.nbr_.size() != e.formed_.size() || e.nbr_start_.empty() ||
      static_cast<std::size_t>(e.nbr_start_.back()) != e.nbr_.size())
    throw core::Error("md: checkpoint state is inconsistent (neighbour list)");
  for (auto j : e.nbr_)
    if (j < 0 || static_cast<std::uint64_t>(j) >= n)
      throw core::Error("md: checkpoint state is inconsistent (neighbour index)");
  e.build_reverse();
  e.stress_step_ = e.step_;  // a saved state carries the stress of its step
#ifdef _OPENMP
  omp_set_dynamic(0);
#endif
  e.params_.validate("checkpoint md.");
  return e;
}

}  // namespace md
