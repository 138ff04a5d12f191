add_executable(mpsquake_host_solver host_solver.cpp)
mpsquake_target_defaults(mpsquake_host_solver)
target_link_libraries(mpsquake_host_solver PRIVATE mpsquake_sim)
if(MPSQUAKE_BUILD_TESTS)
  add_test(NAME example_host_solver COMMAND mpsquake_host_solver)
  set_tests_properties(example_host_solver PROPERTIES LABELS "unit")
endif()

# Hosts of the C API (include/mpsquake/mpsquake.h, libmpsquake.so): C, and
# Fortran when a Fortran compiler is found. Each is run on the column and
# checked bitwise against `mpsquake run` (tests/capi/run_host_check.sh).
if(TARGET mpsquake_capi)
  enable_language(C)
  set(_host_check ${PROJECT_SOURCE_DIR}/tests/capi/run_host_check.sh $<TARGET_FILE:mpsquake>)
  set(_host_case ${PROJECT_SOURCE_DIR}/cases/column-1d.toml lattice.D=4 run.duration_s=1.5)
  add_executable(mpsquake_c_host c_host.c)
  set_target_properties(mpsquake_c_host PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(mpsquake_c_host PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
  target_link_libraries(mpsquake_c_host PRIVATE mpsquake_capi Threads::Threads m)
  if(MPSQUAKE_BUILD_TESTS)
    add_test(NAME c_host_column COMMAND ${_host_check} $<TARGET_FILE:mpsquake_c_host>
             ${CMAKE_CURRENT_BINARY_DIR}/c_host_column ${_host_case})
    set_tests_properties(c_host_column PROPERTIES LABELS "unit" TIMEOUT 120)
  endif()
  include(CheckLanguage)
  check_language(Fortran)
  if(CMAKE_Fortran_COMPILER)
    enable_language(Fortran)
    # the bindings (module mpsquake_f), shared by the Fortran programs
    add_library(mpsquake_fortran_bindings STATIC mpsquake_f.f90)
    set_target_properties(mpsquake_fortran_bindings PROPERTIES Fortran_MODULE_DIRECTORY
                          ${CMAKE_CURRENT_BINARY_DIR}/fortran_modules)
    target_include_directories(mpsquake_fortran_bindings INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/fortran_modules)
    target_compile_options(mpsquake_fortran_bindings PRIVATE -std=f2008 -Wall)
    target_link_libraries(mpsquake_fortran_bindings PUBLIC mpsquake_capi)
    add_executable(mpsquake_fortran_host fortran_host.f90)
    target_compile_options(mpsquake_fortran_host PRIVATE -std=f2008 -Wall -ffp-contract=off)
    target_link_libraries(mpsquake_fortran_host PRIVATE mpsquake_fortran_bindings)
    # a body from the Fortran program's arrays, its own force array
    add_executable(mpsquake_fortran_bar fortran_bar.f90)
    target_compile_options(mpsquake_fortran_bar PRIVATE -std=f2008 -Wall -ffp-contract=off)
    target_link_libraries(mpsquake_fortran_bar PRIVATE mpsquake_fortran_bindings)
    if(MPSQUAKE_BUILD_TESTS)
      add_test(NAME fortran_bar COMMAND mpsquake_fortran_bar)
      set_tests_properties(fortran_bar PROPERTIES LABELS "unit" TIMEOUT 60)
      add_test(NAME fortran_host_column COMMAND ${_host_check} $<TARGET_FILE:mpsquake_fortran_host>
               ${CMAKE_CURRENT_BINARY_DIR}/fortran_host_column ${_host_case})
      set_tests_properties(fortran_host_column PROPERTIES LABELS "unit" TIMEOUT 120)
    endif()
  else()
    message(STATUS "mpsquake: no Fortran compiler found (gfortran: scripts/deps.sh): "
                   "examples/fortran_host.f90 and its test fortran_host_column are not built")
  endif()
endif()
