// pt_model/model.cpp -- right-hand side and crossings of one PT element.
#include "pt_model/model.hpp"

#include "core/error.hpp"

namespace pt {

PtModel::PtModel(const ModelParams& params, double rate, const core::RandomStream& landscape_stream,
                 bool track_energy)
    : params_(params), k0_(params.k0), rate_(rate),
      iface_(params.landscape, params.aging, landscape_stream), track_energy_(track_energy) {
  if (!(rate >= 0)) throw core::Error("pt rate gdot = " + std::to_string(rate) + " is out of range: must be >= 0");
}

double PtModel::energy(double tt, double xx) const {
  const double s = sigma(tt, xx);
  return iface_.potential(tt, xx) + s * s / (2.0 * k0_);
}

void PtModel::rhs(double tt, const double* y, double* dy) const {
  const double s = sigma(tt, y[0]);
  const double v = iface_.force(tt, y[0]) + s;
  dy[0] = v;
  dy[1] = s;
  dy[2] = s * s;
  if (track_energy_) {
    dy[3] = rate_ * s;
    dy[4] = v * v;
    dy[5] = iface_.potential_rate(tt, y[0]);
  }
}

void PtModel::cross(int direction, double tt, double xx) {
  const double before = iface_.potential(tt, xx);
  iface_.enter(direction, tt);
  jump_energy += iface_.potential(tt, xx) - before;
  t = tt;
  x = xx;
}

}  // namespace pt
