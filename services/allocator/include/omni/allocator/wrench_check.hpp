#ifndef OMNI_ALLOCATOR_WRENCH_CHECK_HPP
#define OMNI_ALLOCATOR_WRENCH_CHECK_HPP

#include "omni/allocator/allocation_model.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::allocator {

// What a wrench_setpoint must satisfy before it reaches an allocator. "Absurd" is ten times
// what all rotors together could produce: far outside anything a working controller asks for,
// yet a saturating demand still passes, because saturating is the allocators' job.
class WrenchCheck {
 public:
  explicit WrenchCheck(const AllocationModel& model);

  // nullptr if the wrench may be allocated, else why not. Stamps are the pipeline's to judge.
  const char* reason_to_reject(const msg::WrenchSetpoint& wrench) const;

  double force_bound_n() const { return force_bound_n_; }
  double torque_bound_nm() const { return torque_bound_nm_; }

 private:
  double force_bound_n_ = 0.0;
  double torque_bound_nm_ = 0.0;
};

}  // namespace omni::allocator

#endif
