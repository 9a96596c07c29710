#ifndef OMNI_ALLOCATOR_ALLOCATOR_REGISTRY_HPP
#define OMNI_ALLOCATOR_ALLOCATOR_REGISTRY_HPP

#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "omni/allocator/allocator.hpp"

namespace omni::allocator {

// Every allocator by the name commands, flags and config files use for it.
inline constexpr std::array<std::string_view, 3> kAllocatorNames = {"pseudo_inverse", "constrained",
                                                                    "conventional"};

// nullptr for a name not in kAllocatorNames. The allocator keeps a reference to the model.
std::unique_ptr<Allocator> make_allocator(std::string_view name, const AllocationModel& model);

// "pseudo_inverse, constrained, conventional", for error messages and acks.
std::string known_allocators();

}  // namespace omni::allocator

#endif
