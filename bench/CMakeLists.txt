# bench/: Google Benchmark programs (see bench/README.md).
#   bench_kernels  kernels per isa / precision / threads, the elastic step on
#                  the library's storage options, STREAM triad.
#   bench_failure  the cost of failure and contacts: elastic against failure
#                  step from 5 k to 320 k particles, contact detection's share,
#                  the centrifuge-collapse scene's particles.
# bench/lammps/ holds scripts only (no CMake); bench/dispersion/ is added
# when it has a CMakeLists.txt.
find_package(benchmark REQUIRED)

add_executable(bench_kernels bench_kernels.cpp)
mpsquake_target_defaults(bench_kernels)
target_link_libraries(bench_kernels PRIVATE mpsquake_sim benchmark::benchmark)

add_executable(bench_failure bench_failure.cpp)
mpsquake_target_defaults(bench_failure)
target_link_libraries(bench_failure PRIVATE mpsquake_sim benchmark::benchmark)
# the centrifuge scene file of this source tree (MPSQUAKE_CENTRIFUGE_SCENE overrides it)
target_compile_definitions(bench_failure PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dispersion/CMakeLists.txt)
  add_subdirectory(dispersion)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/surface_wave/CMakeLists.txt)
  add_subdirectory(surface_wave)
endif()

add_subdirectory(campaign)

if(TARGET mpsquake_capi)
  add_subdirectory(capi)  # bench_capi: the C API's boundary
endif()
