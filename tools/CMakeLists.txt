add_subdirectory(omnictl)
