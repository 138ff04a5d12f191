# mpsquake_sim: the thin simulation layer (step graph, verification scenes)
# and the mpsquake program.
add_library(mpsquake_sim solver.cpp verification.cpp scenes.cpp verification_lattice.cpp verification_rayleigh.cpp verification_cantilever.cpp)
add_library(mpsquake::sim ALIAS mpsquake_sim)
mpsquake_target_defaults(mpsquake_sim)
target_link_libraries(mpsquake_sim PUBLIC mpsquake_kernels)
set_target_properties(mpsquake_sim PROPERTIES EXPORT_NAME sim)

find_package(CLI11 REQUIRED)
add_executable(mpsquake main.cpp)
mpsquake_target_defaults(mpsquake)
target_link_libraries(mpsquake PRIVATE mpsquake_sim CLI11::CLI11)
