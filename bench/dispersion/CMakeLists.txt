# bench/dispersion: P- and S-wave dispersion of the MPS lattice (speed against
# particles per wavelength), written to bench/results/dispersion.csv; plot it
# with plot_dispersion.py (see README.md). The scenes are the kernel
# library's (kernels/verification/verification_lattice.cpp).
if(NOT TARGET mpsquake_sim)
  return()
endif()
add_executable(mpsquake_dispersion dispersion.cpp)
mpsquake_target_defaults(mpsquake_dispersion)
target_link_libraries(mpsquake_dispersion PRIVATE mpsquake_sim)
target_compile_definitions(mpsquake_dispersion PRIVATE
  MPSQUAKE_RESULTS_DIR="${PROJECT_SOURCE_DIR}/bench/results")
