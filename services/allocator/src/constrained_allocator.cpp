#include "omni/allocator/constrained_allocator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/QR>

#include "omni/msg/allocator_status.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::allocator {

namespace {
int chord_count(const RotorLimits& lim) {
  const double span = lim.tilt_max_rad - lim.tilt_min_rad;
  return std::max(1, static_cast<int>(std::ceil(span / ConstrainedAllocator::kChordSpan - 1e-9)));
}
}  // namespace

ConstrainedAllocator::ConstrainedAllocator(const AllocationModel& model, Tilt tilt)
    : model_(model),
      tilt_(tilt),
      name_(tilt == Tilt::kFree ? "constrained" : "conventional"),
      unknowns_(tilt == Tilt::kFree ? model.input_count() : model.rotor_count()) {
  const int rotors = model.rotor_count();
  int count = 0;
  for (int i = 0; i < rotors; ++i)
    count += tilt == Tilt::kFree ? 3 + chord_count(model.limits(i)) : 2;
  if (count > PolytopeLeastSquares::kMaxConstraints) {
    throw std::invalid_argument("constrained allocator: too many constraints");
  }
  PolytopeLeastSquares::ConstraintMatrix a =
      PolytopeLeastSquares::ConstraintMatrix::Zero(count, unknowns_);
  PolytopeLeastSquares::ConstraintVector b = PolytopeLeastSquares::ConstraintVector::Zero(count);
  interior_.setZero(unknowns_);
  int row = 0;
  const auto add = [&](int rotor, Limit limit) -> int {
    rows_[static_cast<std::size_t>(row)] = {rotor, limit};
    return row++;
  };
  for (int i = 0; i < rotors; ++i) {
    const RotorLimits& lim = model.limits(i);
    if (tilt == Tilt::kLocked) {
      int r = add(i, Limit::kThrustLower);
      a(r, i) = -1.0;
      b(r) = -lim.thrust_min_n;
      r = add(i, Limit::kThrustUpper);
      a(r, i) = 1.0;
      b(r) = lim.thrust_max_n;
      interior_(i) = 0.5 * (lim.thrust_min_n + lim.thrust_max_n);
      continue;
    }
    const int lat = 2 * i;
    const int ver = 2 * i + 1;
    int r = add(i, Limit::kThrustLower);
    a(r, ver) = -1.0;
    b(r) = -lim.thrust_min_n;
    r = add(i, Limit::kTiltUpper);
    a(r, lat) = std::cos(lim.tilt_max_rad);
    a(r, ver) = -std::sin(lim.tilt_max_rad);
    r = add(i, Limit::kTiltLower);
    a(r, lat) = -std::cos(lim.tilt_min_rad);
    a(r, ver) = std::sin(lim.tilt_min_rad);
    const int chords = chord_count(lim);
    const double width = (lim.tilt_max_rad - lim.tilt_min_rad) / chords;
    for (int k = 0; k < chords; ++k) {
      const double mid = lim.tilt_min_rad + (k + 0.5) * width;
      r = add(i, Limit::kThrustUpper);
      a(r, lat) = std::sin(mid);
      a(r, ver) = std::cos(mid);
      b(r) = lim.thrust_max_n * std::cos(0.5 * width);
    }
    interior_(ver) = 0.5 * (lim.thrust_min_n + lim.thrust_max_n * std::cos(0.5 * width));
  }
  solver_ = std::make_unique<PolytopeLeastSquares>(a, b);

  const Effectiveness& full = model.effectiveness();
  b_.resize(6, unknowns_);
  for (int c = 0; c < unknowns_; ++c) {
    b_.col(c) = tilt == Tilt::kFree ? full.col(c) : full.col(2 * c + 1);
  }
  priority_axes_ = {{{kTauX, kTauY}, {kFz, 0}, {kTauZ, 0}, {kFx, kFy}}};
  priority_axis_count_ = {2, 1, 1, 2};
  for (std::size_t s = 0; s < priority_stages_.size(); ++s) {
    priority_stages_[s].resize(priority_axis_count_[s], unknowns_);
    for (int k = 0; k < priority_axis_count_[s]; ++k) {
      priority_stages_[s].row(k) = b_.row(priority_axes_[s][static_cast<std::size_t>(k)]);
    }
  }
  u_.setZero(model.input_count());
  const Eigen::MatrixXd b_dense = b_;
  pinv_ = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(b_dense).pseudoInverse();
  candidate_.setZero(unknowns_);
  for (int axis = 0; axis < 6; ++axis) {
    reachable_axes_(axis) = b_.row(axis).cwiseAbs().maxCoeff() > 1e-12 ? 1.0 : 0.0;
  }
}

const char* ConstrainedAllocator::refuses_mode(std::uint8_t control_mode) const {
  if (tilt_ == Tilt::kLocked && control_mode == msg::CONTROL_MODE_OMNI) {
    return "conventional holds every tilt at 0, so it would drop the lateral force omni mode "
           "commands; switch the controller to conventional mode first";
  }
  return nullptr;
}

double ConstrainedAllocator::chord_thrust_loss() const {
  if (tilt_ == Tilt::kLocked) return 0.0;
  double worst = 0.0;
  for (int i = 0; i < model_.rotor_count(); ++i) {
    const RotorLimits& lim = model_.limits(i);
    const double width = (lim.tilt_max_rad - lim.tilt_min_rad) / chord_count(lim);
    worst = std::max(worst, 1.0 - std::cos(0.5 * width));
  }
  return worst;
}

void ConstrainedAllocator::inputs_from_unknowns(const PolytopeLeastSquares::Vector& x,
                                                InputVector& u) const {
  if (tilt_ == Tilt::kFree) {
    u = x;
    return;
  }
  u.setZero(model_.input_count());
  for (int i = 0; i < model_.rotor_count(); ++i) u(2 * i + 1) = x(i);
}

void ConstrainedAllocator::allocate(const model::WrenchVector& demand_in, RotorSetpoints& out) {
  // The pipeline never passes a non-finite wrench; should one arrive anyway, idle is the answer.
  model::WrenchVector demand = demand_in;
  if (!demand.allFinite()) demand.setZero();
  PolytopeLeastSquares& solver = *solver_;

  const double tolerance = 1e-9 * (1.0 + demand.cwiseAbs().maxCoeff());
  // The minimum-norm exact solution, when it is within the limits, is already the answer of
  // every stage below: the common unsaturated case then costs one matrix-vector product.
  // Axes no input can move (the lateral force when the tilts are locked) are left to the
  // pipeline's unallocated report: B+ v already does the best possible there, and every stage
  // would leave them as they are.
  candidate_.noalias() = pinv_ * demand;
  const model::WrenchVector miss_direct = (b_ * candidate_ - demand).cwiseProduct(reachable_axes_);
  if (miss_direct.cwiseAbs().maxCoeff() <= tolerance && solver.violation(candidate_) <= 0.0) {
    solver.start(candidate_);
    finish(out);
    return;
  }
  // Always from the same interior point, never from the last answer: on uncorrelated wrenches
  // the last answer sits at some far vertex and the stages need 3-4 times the iterations from
  // there (X500, saturating: 83 mean, 160 at p99.9, against 25 and 39), and the worst case is
  // what bounds the control cycle.
  solver.start(interior_);
  PolytopeLeastSquares::RowsVector target;
  for (std::size_t s = 0; s < priority_stages_.size(); ++s) {
    target.resize(priority_axis_count_[s]);
    for (int k = 0; k < priority_axis_count_[s]; ++k) {
      target(k) = demand(priority_axes_[s][static_cast<std::size_t>(k)]);
    }
    solver.minimise(priority_stages_[s], target);
  }
  solver.minimise_norm();
  finish(out);
}

void ConstrainedAllocator::finish(RotorSetpoints& out) {
  PolytopeLeastSquares& solver = *solver_;
  if (!solver.x().allFinite()) {
    // The interior point keeps the answer within limits, but it is not an answer to the demand:
    // marked, so the pipeline holds its last good command instead (allocator_pipeline.hpp).
    solver.start(interior_);
    out.met_non_finite = true;
  }
  inputs_from_unknowns(solver.x(), u_);
  model_.rotors_from_inputs(u_, out);
  out.clear_saturation();
  for (int j = 0; j < solver.constraint_count(); ++j) {
    const Row& r = rows_[static_cast<std::size_t>(j)];
    const RotorLimits& lim = model_.limits(r.rotor);
    if (solver.slack(j) > 1e-9 * (1.0 + lim.thrust_max_n)) continue;
    const auto k = static_cast<std::size_t>(r.rotor);
    switch (r.limit) {
      case Limit::kThrustLower:
        out.thrust_saturation[k] = msg::SATURATION_LOWER;
        break;
      case Limit::kThrustUpper:
        out.thrust_saturation[k] = msg::SATURATION_UPPER;
        break;
      case Limit::kTiltLower:
        if (lim.tilt_min_rad < 0.0) out.tilt_saturation[k] = msg::SATURATION_LOWER;
        break;
      case Limit::kTiltUpper:
        if (lim.tilt_max_rad > 0.0) out.tilt_saturation[k] = msg::SATURATION_UPPER;
        break;
    }
  }
  model_.enforce_limits(out);
}

}  // namespace omni::allocator
