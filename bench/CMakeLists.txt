# bench/: Google Benchmark programs (see bench/README.md).
#   bench_kernels  kernels per isa / precision / threads, the elastic step,
#                  STREAM triad, and the half-list prototypes of bench/alt/.
#   bench_failure  the cost of failure and contacts: elastic against failure
#                  step from 5 k to 320 k particles, contact detection's share,
#                  the centrifuge-collapse scene's particles.
# bench/lammps/ holds scripts only (no CMake); bench/dispersion/ is added
# when it has a CMakeLists.txt.
find_package(benchmark REQUIRED)

add_executable(bench_kernels bench_kernels.cpp alt/halflist.cpp alt/fused.cpp alt/layout.cpp)
mpsquake_target_defaults(bench_kernels)
target_link_libraries(bench_kernels PRIVATE mpsquake_sim benchmark::benchmark)

add_executable(bench_failure bench_failure.cpp)
mpsquake_target_defaults(bench_failure)
target_link_libraries(bench_failure PRIVATE mpsquake_sim benchmark::benchmark)
# the centrifuge scene file of this source tree (MPSQUAKE_CENTRIFUGE_SCENE overrides it)
target_compile_definitions(bench_failure PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(_bench_x86 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(_bench_x86 ON)
endif()
if(MPSQUAKE_SIMD AND _bench_x86)
  # the prototypes' kernels, one TU per instruction set with the library's flags
  target_sources(bench_kernels PRIVATE alt/halflist_avx2.cpp alt/halflist_avx512.cpp alt/fused_avx2.cpp alt/fused_avx512.cpp alt/layout_avx2.cpp alt/layout_avx512.cpp)
  set_source_files_properties(alt/halflist_avx2.cpp alt/fused_avx2.cpp alt/layout_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(alt/halflist_avx512.cpp alt/fused_avx512.cpp alt/layout_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512cd;-mavx512dq;-mavx512bw;-mavx512vl;-mfma;-Wno-maybe-uninitialized")
  get_target_property(_bench_xsimd_inc xsimd INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(bench_kernels SYSTEM PRIVATE ${_bench_xsimd_inc})
  # kernels/sincos.hpp: the prototypes integrate with the library's own sin/cos
  target_include_directories(bench_kernels PRIVATE ${PROJECT_SOURCE_DIR}/kernels)
else()
  target_sources(bench_kernels PRIVATE alt/no_simd_stubs.cpp)
  message(STATUS "bench: no x86 SIMD, the prototypes of bench/alt are not built")
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dispersion/CMakeLists.txt)
  add_subdirectory(dispersion)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/surface_wave/CMakeLists.txt)
  add_subdirectory(surface_wave)
endif()
