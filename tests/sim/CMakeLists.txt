# Simulation-layer tests: input motions, scene files, result files, the
# mpsquake program (label "unit" for the fast ones).
foreach(_t motion scene_file output output_kill scene_cases simulation snapshot_fields save_restore step_table receiver_filter campaign biaxial_fit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${_t}.cpp)
    mpsquake_add_test(NAME sim_${_t} LABELS unit SOURCES test_${_t}.cpp TIMEOUT 120)
  endif()
endforeach()

# sim_output, sim_output_kill and sim_snapshot_fields read result.h5 back with the HDF5 C API.
find_package(HDF5 REQUIRED COMPONENTS C)
foreach(_t sim_output sim_output_kill sim_snapshot_fields)
  if(TARGET ${_t})
    target_link_libraries(${_t} PRIVATE ${HDF5_C_LIBRARIES})
    target_include_directories(${_t} SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
    target_compile_definitions(${_t} PRIVATE ${HDF5_C_DEFINITIONS})
  endif()
endforeach()

foreach(_t sim_scene_cases sim_simulation sim_snapshot_fields sim_save_restore sim_step_table sim_campaign)
  if(TARGET ${_t})
    target_compile_definitions(${_t} PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
