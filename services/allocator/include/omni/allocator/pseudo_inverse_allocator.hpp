#ifndef OMNI_ALLOCATOR_PSEUDO_INVERSE_ALLOCATOR_HPP
#define OMNI_ALLOCATOR_PSEUDO_INVERSE_ALLOCATOR_HPP

// The paper's allocator: u = B+ v with the Moore-Penrose pseudo-inverse B+ precomputed, then
// per rotor T = |(lat, ver)|, beta = atan2(lat, ver) (Omega follows from T in the pipeline).
//
// Limits: B+ knows nothing of the actuator limits. Saturation is handled by clipping T to
// [T_min, T_max] and beta to the tilt range afterwards, rotor by rotor, and reported in the
// saturation flags; do not expect good tracking once anything clips, because the clipped
// rotors' share is not redistributed. The minimum-norm solution spreads vertical thrust
// evenly, which is what limits its lateral envelope (DESIGN §6).

#include "omni/allocator/allocator.hpp"

namespace omni::allocator {

class PseudoInverseAllocator final : public Allocator {
 public:
  explicit PseudoInverseAllocator(const AllocationModel& model);

  std::string_view name() const override { return "pseudo_inverse"; }
  const char* refuses_mode(std::uint8_t) const override { return nullptr; }
  void allocate(const model::WrenchVector& demand, RotorSetpoints& out) override;

  // The unclipped u = B+ v, for tests and tools.
  void unclipped_inputs(const model::WrenchVector& demand, InputVector& u) const;

 private:
  const AllocationModel& model_;
  Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxInputs, 6> pinv_;
  InputVector u_;
};

}  // namespace omni::allocator

#endif
