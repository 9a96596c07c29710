add_library(omni_estimator STATIC src/estimator_pipeline.cpp)
target_include_directories(omni_estimator PUBLIC include)
target_link_libraries(omni_estimator PUBLIC omni_msg)

add_executable(omni-estimator main.cpp)
target_link_libraries(omni-estimator PRIVATE omni_estimator omni_runtime)
install(TARGETS omni-estimator)
