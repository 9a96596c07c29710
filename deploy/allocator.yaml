# omni-allocator's config (format: services/allocator/include/omni/allocator/allocator_config.hpp).
# `--allocator NAME` on the command line overrides `allocator`.
allocator: pseudo_inverse  # pseudo_inverse | constrained | conventional
blend_window_s: 0.05       # live-swap blend of thrust and tilt; 0 = switch in one step
