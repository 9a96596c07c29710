#include "omni/allocator/pseudo_inverse_allocator.hpp"

#include <Eigen/QR>

#include "omni/msg/allocator_status.hpp"

namespace omni::allocator {

PseudoInverseAllocator::PseudoInverseAllocator(const AllocationModel& model) : model_(model) {
  const Eigen::MatrixXd b = model.effectiveness();
  pinv_ = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(b).pseudoInverse();
  u_.setZero(model.input_count());
}

void PseudoInverseAllocator::unclipped_inputs(const model::WrenchVector& demand,
                                              InputVector& u) const {
  u.noalias() = pinv_ * demand;
}

void PseudoInverseAllocator::allocate(const model::WrenchVector& demand, RotorSetpoints& out) {
  unclipped_inputs(demand, u_);
  model_.rotors_from_inputs(u_, out);
  out.clear_saturation();
  for (int i = 0; i < model_.rotor_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RotorLimits& lim = model_.limits(i);
    if (out.thrust_n[k] > lim.thrust_max_n) {
      out.thrust_n[k] = lim.thrust_max_n;
      out.thrust_saturation[k] = msg::SATURATION_UPPER;
    } else if (out.thrust_n[k] < lim.thrust_min_n) {
      out.thrust_n[k] = lim.thrust_min_n;
      out.thrust_saturation[k] = msg::SATURATION_LOWER;
    }
    if (out.tilt_rad[k] > lim.tilt_max_rad) {
      out.tilt_rad[k] = lim.tilt_max_rad;
      out.tilt_saturation[k] = msg::SATURATION_UPPER;
    } else if (out.tilt_rad[k] < lim.tilt_min_rad) {
      out.tilt_rad[k] = lim.tilt_min_rad;
      out.tilt_saturation[k] = msg::SATURATION_LOWER;
    }
  }
  model_.enforce_limits(out);
}

}  // namespace omni::allocator
