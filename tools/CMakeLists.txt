add_subdirectory(omnictl)
add_subdirectory(launch)
