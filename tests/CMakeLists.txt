# Test tiers (labels): unit (fast kernel and invariant tests), verification
# (exact answers; seconds each), long (minutes; still runs in CI, sized to
# fit). `ctest -L unit` runs one tier.
find_package(Catch2 2 REQUIRED)

add_library(mpsquake_test_main STATIC test_main.cpp)
target_link_libraries(mpsquake_test_main PUBLIC Catch2::Catch2 mpsquake_sim)
mpsquake_target_defaults(mpsquake_test_main)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/support/exact.cpp)
  add_library(mpsquake_exact STATIC support/exact.cpp)
  target_include_directories(mpsquake_exact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  mpsquake_target_defaults(mpsquake_exact)
endif()

# mpsquake_add_test(NAME name LABELS l1 [l2] SOURCES a.cpp ... [TIMEOUT s])
function(mpsquake_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "LABELS;SOURCES" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE mpsquake_test_main)
  if(TARGET mpsquake_exact)
    target_link_libraries(${T_NAME} PRIVATE mpsquake_exact)
  endif()
  mpsquake_target_defaults(${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --durations yes)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
endfunction()

foreach(_sub support kernels verification sim failure cli calculix package capi python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_sub}/CMakeLists.txt)
    add_subdirectory(${_sub})
  endif()
endforeach()
