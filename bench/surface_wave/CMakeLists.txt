# bench/surface_wave: speed of a surface pulse along a lattice-axis surface
# and along a 45-degree staircase cut (README.md).
add_executable(mpsquake_surface_wave surface_wave.cpp)
mpsquake_target_defaults(mpsquake_surface_wave)
target_link_libraries(mpsquake_surface_wave PRIVATE mpsquake_sim)
target_compile_definitions(mpsquake_surface_wave PRIVATE
  MPSQUAKE_RESULTS_DIR="${PROJECT_SOURCE_DIR}/bench/results")
