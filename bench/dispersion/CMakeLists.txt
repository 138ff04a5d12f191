# bench/dispersion: P- and S-wave dispersion of the MPS lattice (speed against
# particles per wavelength), written to bench/results/dispersion.csv; plot it
# with plot_dispersion.py (see README.md). Needs sim/verification_lattice.cpp
# in mpsquake_sim.
if(NOT TARGET mpsquake_sim)
  return()
endif()
get_target_property(_disp_sim_sources mpsquake_sim SOURCES)
string(FIND "${_disp_sim_sources}" "verification_lattice.cpp" _disp_pos)
if(_disp_pos EQUAL -1)
  message(WARNING "mpsquake_sim lacks sim/verification_lattice.cpp: mpsquake_dispersion not built")
  return()
endif()
add_executable(mpsquake_dispersion dispersion.cpp)
mpsquake_target_defaults(mpsquake_dispersion)
target_link_libraries(mpsquake_dispersion PRIVATE mpsquake_sim)
target_compile_definitions(mpsquake_dispersion PRIVATE
  MPSQUAKE_RESULTS_DIR="${PROJECT_SOURCE_DIR}/bench/results")
