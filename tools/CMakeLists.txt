add_subdirectory(omnictl)
add_subdirectory(launch)
add_subdirectory(envelope)
add_subdirectory(fly)
