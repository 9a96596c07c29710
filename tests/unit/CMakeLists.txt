add_subdirectory(bus)
add_subdirectory(model)
