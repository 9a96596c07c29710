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
    const bool above = out.tilt_rad[k] > lim.tilt_max_rad;
    const bool below = out.tilt_rad[k] < lim.tilt_min_rad;
    if (above || below) {
      out.tilt_rad[k] = above ? lim.tilt_max_rad : lim.tilt_min_rad;
      out.tilt_saturation[k] = above ? msg::SATURATION_UPPER : msg::SATURATION_LOWER;
      // Along the clipped direction the rotor can give only the demand's component on it. The
      // demand's whole length there pushed harder than asked, and for a demand pointing down
      // (ver < 0, whose angle is near 180 degrees) it pushed up instead.
      out.thrust_n[k] =
          u_(2 * i) * std::sin(out.tilt_rad[k]) + u_(2 * i + 1) * std::cos(out.tilt_rad[k]);
      // Nothing of the demand along any direction the gimbal reaches: the rotor idles upright,
      // rather than at a limit whose side a near-zero lateral part would flip from step to step.
      if (out.thrust_n[k] <= lim.thrust_min_n) {
        out.tilt_rad[k] = 0.0;
        out.tilt_saturation[k] = 0;  // not at a limit now: the thrust's saturation says why
      }
    }
    if (out.thrust_n[k] > lim.thrust_max_n) {
      out.thrust_n[k] = lim.thrust_max_n;
      out.thrust_saturation[k] = msg::SATURATION_UPPER;
    } else if (out.thrust_n[k] < lim.thrust_min_n) {
      out.thrust_n[k] = lim.thrust_min_n;
      out.thrust_saturation[k] = msg::SATURATION_LOWER;
    }
  }
  model_.enforce_limits(out);
}

}  // namespace omni::allocator
