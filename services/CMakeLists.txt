add_subdirectory(estimator)
add_subdirectory(controller)
add_subdirectory(allocator)
add_subdirectory(hal/sim)
