#ifndef OMNI_ALLOCATOR_ALLOCATOR_CONFIG_HPP
#define OMNI_ALLOCATOR_ALLOCATOR_CONFIG_HPP

// The allocator service's config file (deploy/allocator.yaml):
//   allocator: pseudo_inverse   # start-up allocator, one of allocator_registry.hpp's names
//   blend_window_s: 0.05        # live-swap blend, within [0, 1] s; 0 switches in one step
// Both keys are optional; unknown keys are errors, so a typo cannot fall back to a default.

#include <filesystem>
#include <string>

#include "omni/allocator/allocator_pipeline.hpp"

namespace omni::allocator {

// Throws std::runtime_error naming the file and the field for the first problem found.
PipelineOptions load_allocator_config(const std::filesystem::path& path, PipelineOptions base = {});
PipelineOptions parse_allocator_config(const std::string& yaml_text, const std::string& origin,
                                       PipelineOptions base = {});

}  // namespace omni::allocator

#endif
