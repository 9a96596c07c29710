#ifndef OMNI_ALLOCATOR_ALLOCATOR_HPP
#define OMNI_ALLOCATOR_ALLOCATOR_HPP

#include <cstdint>
#include <string_view>

#include "omni/allocator/allocation_model.hpp"
#include "omni/model/wrench.hpp"

namespace omni::allocator {

// One control allocation method (the ControlAllocation half of PX4's split): a demanded
// wrench v = [tau; f] (FRD, torque about the centre of mass) in, per-rotor thrust and tilt
// out. Every answer is finite and within the rotor limits, whatever v is; how close B u comes
// to v is the pipeline's to report. Instances are made once, at start-up, so allocate() must
// not touch the heap.
class Allocator {
 public:
  virtual ~Allocator() = default;

  virtual std::string_view name() const = 0;
  // nullptr when the allocator can serve the control mode (msg::CONTROL_MODE_*), else why not.
  virtual const char* refuses_mode(std::uint8_t control_mode) const = 0;
  virtual void allocate(const model::WrenchVector& demand, RotorSetpoints& out) = 0;
  // Forget any warm start (after a disarm, or a clock change).
  virtual void reset() {}
};

}  // namespace omni::allocator

#endif
