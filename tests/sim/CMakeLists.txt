# Simulation-layer tests: input motions, scene files, result files, the
# mpsquake program (label "unit" for the fast ones).
foreach(_t motion scene_file output scene_cases simulation step_table)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${_t}.cpp)
    mpsquake_add_test(NAME sim_${_t} LABELS unit SOURCES test_${_t}.cpp TIMEOUT 120)
  endif()
endforeach()

# sim_output reads result.h5 back with the HDF5 C API.
if(TARGET sim_output)
  find_package(HDF5 REQUIRED COMPONENTS C)
  target_link_libraries(sim_output PRIVATE ${HDF5_C_LIBRARIES})
  target_include_directories(sim_output SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(sim_output PRIVATE ${HDF5_C_DEFINITIONS})
endif()

foreach(_t sim_scene_cases sim_simulation sim_step_table)
  if(TARGET ${_t})
    target_compile_definitions(${_t} PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
