#include "omni/allocator/allocator_registry.hpp"

#include "omni/allocator/constrained_allocator.hpp"
#include "omni/allocator/pseudo_inverse_allocator.hpp"

namespace omni::allocator {

std::unique_ptr<Allocator> make_allocator(std::string_view name, const AllocationModel& model) {
  if (name == "pseudo_inverse") return std::make_unique<PseudoInverseAllocator>(model);
  if (name == "constrained") {
    return std::make_unique<ConstrainedAllocator>(model, ConstrainedAllocator::Tilt::kFree);
  }
  if (name == "conventional") {
    return std::make_unique<ConstrainedAllocator>(model, ConstrainedAllocator::Tilt::kLocked);
  }
  return nullptr;
}

std::string known_allocators() {
  std::string list;
  for (std::string_view n : kAllocatorNames) {
    if (!list.empty()) list += ", ";
    list += n;
  }
  return list;
}

}  // namespace omni::allocator
