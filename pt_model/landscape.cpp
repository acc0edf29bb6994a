// pt_model/landscape.cpp -- lazily drawn wells and the aging interface element.
#include "pt_model/landscape.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace pt {

Landscape::Landscape(const LandscapeParams& params, const core::RandomStream& stream)
    : params_(params), right_(stream.split(1)), left_(stream.split(2)) {
  const double d = right_.uniform(params_.delta_min, params_.delta_max);
  wells_.push_back(Well{-0.5 * d, 0.5 * d});
}

const Well& Landscape::well(std::int64_t k) {
  while (k >= first_ + std::int64_t(wells_.size())) {
    const double left = wells_.back().right;
    wells_.push_back(Well{left, left + right_.uniform(params_.delta_min, params_.delta_max)});
  }
  while (k < first_) {
    if (forgot_)
      throw core::Error("landscape: well " + std::to_string(k) + " was forgotten (only wells from " +
                        std::to_string(first_) + " on are kept); a backward slip went too far");
    const double right = wells_.front().left;
    wells_.push_front(Well{right - left_.uniform(params_.delta_min, params_.delta_max), right});
    --first_;
  }
  return wells_[std::size_t(k - first_)];
}

void Landscape::forget_before(std::int64_t k) {
  while (first_ < k && wells_.size() > 1) {
    wells_.pop_front();
    ++first_;
    forgot_ = true;
  }
}

namespace {
constexpr double kPi = std::numbers::pi;
}

double Landscape::force(const Well& w, double x, double g) const {
  const double u = x - w.centre();
  if (params_.kind == LandscapeKind::parabolic) return -2.0 * g * u;
  const double d = w.width();
  return -g * (d / kPi) * std::sin(2.0 * kPi * u / d);
}

double Landscape::curvature(const Well& w, double x, double g) const {
  if (params_.kind == LandscapeKind::parabolic) return 2.0 * g;
  const double d = w.width();
  return 2.0 * g * std::cos(2.0 * kPi * (x - w.centre()) / d);
}

double Landscape::potential(const Well& w, double x, double g) const {
  const double u = x - w.centre();
  if (params_.kind == LandscapeKind::parabolic) return g * u * u;
  const double d = w.width();
  return g * d * d / (2.0 * kPi * kPi) * (1.0 - std::cos(2.0 * kPi * u / d));
}

double Landscape::max_force(const Well& w, double g) const {
  return params_.kind == LandscapeKind::parabolic ? g * w.width() : g * w.width() / kPi;
}

Interface::Interface(const LandscapeParams& landscape, const aging::Aging& aging,
                     const core::RandomStream& stream, std::int64_t keep)
    : land_(landscape, stream), aging_(aging), keep_(keep < 1 ? 1 : keep) {
  well_ = land_.well(0);
}

double Interface::potential_rate(double t, double x) const {
  if (aging_.frozen) return 0.0;
  return land_.potential(well_, x, aging_.derivative(age(t)));
}

void Interface::enter(int direction, double t) {
  place(index_ + (direction > 0 ? 1 : -1), t);
  ++crossings_;
}

void Interface::place(std::int64_t k, double t_entry) {
  index_ = k;
  well_ = land_.well(k);
  t_entry_ = t_entry;
  if (land_.stored() > std::size_t(4 * keep_)) land_.forget_before(index_ - keep_);
}

}  // namespace pt
