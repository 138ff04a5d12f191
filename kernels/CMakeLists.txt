# mpsquake_kernels: storage, lattice generation, the kernels (scalar
# twins + xsimd per instruction set), dispatch, executors, time step, and the
# steppers that run them as a step graph (elastic_solver, failure_solver).
add_library(mpsquake_kernels
  dispatch.cpp
  elastic_scalar.cpp
  failure_scalar.cpp
  failure_state.cpp
  contacts.cpp
  walls.cpp
  model.cpp
  lattice_build.cpp
  diagnostics.cpp
  timestep.cpp
  executor.cpp
  solver.cpp
  failure_solver.cpp
  failure_step.cpp
  verification/verification.cpp
  verification/verification_cantilever.cpp
  verification/verification_lattice.cpp
  verification/verification_rayleigh.cpp)
add_library(mpsquake::kernels ALIAS mpsquake_kernels)
mpsquake_target_defaults(mpsquake_kernels)
target_include_directories(mpsquake_kernels PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mpsquake_kernels PUBLIC TBB::tbb Threads::Threads)
# Eigen is used privately (Lanczos tridiagonal eigenvalues): header-only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(mpsquake_kernels PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
set_target_properties(mpsquake_kernels PROPERTIES EXPORT_NAME kernels OUTPUT_NAME mpsquake_kernels)

set(_x86 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(_x86 ON)
endif()
if(MPSQUAKE_SIMD AND _x86)
  # One translation unit per instruction set, each with its own flags; the
  # dispatcher only calls a set the CPU reports (xsimd's cpuid).
  set(_isa_flags_sse2 "")
  set(_isa_flags_avx2 -mavx2 -mfma)
  set(_isa_flags_avx512 -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl -mfma)
  foreach(_isa sse2 avx2 avx512)
    target_sources(mpsquake_kernels PRIVATE elastic_${_isa}.cpp failure_${_isa}.cpp)
    set_source_files_properties(elastic_${_isa}.cpp failure_${_isa}.cpp PROPERTIES COMPILE_OPTIONS "${_isa_flags_${_isa}}")
  endforeach()
  # xsimd is header-only: take its include directory only (its CMake target
  # drags in a link to xtl, which Debian ships without a library).
  get_target_property(_xsimd_inc xsimd INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(mpsquake_kernels SYSTEM PRIVATE ${_xsimd_inc})
  set_source_files_properties(elastic_avx512.cpp failure_avx512.cpp PROPERTIES COMPILE_OPTIONS "${_isa_flags_avx512};-Wno-maybe-uninitialized;-Wno-uninitialized")
  target_compile_definitions(mpsquake_kernels PRIVATE MPSQUAKE_HAVE_X86_SIMD=1)
else()
  target_compile_definitions(mpsquake_kernels PRIVATE MPSQUAKE_HAVE_X86_SIMD=0)
endif()
