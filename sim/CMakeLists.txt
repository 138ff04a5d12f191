# mpsquake_sim: the thin simulation layer (step graph, verification scenes,
# input motions, scene files, result files) and the mpsquake program.
find_package(tomlplusplus REQUIRED)
enable_language(C)  # FindHDF5 probes with a C compiler
find_package(HDF5 REQUIRED COMPONENTS C)

add_library(mpsquake_sim solver.cpp failure_solver.cpp failure_step.cpp verification.cpp scenes.cpp verification_lattice.cpp
            verification_rayleigh.cpp verification_cantilever.cpp
            motion.cpp scene_file.cpp scene/toml_reader.cpp scene/overrides.cpp
            scene/geometry_checks.cpp scene/read_lattice.cpp scene/read_materials.cpp
            scene/read_geometry.cpp scene/read_failure.cpp scene/read_base.cpp
            scene/read_motion.cpp scene/read_run.cpp
            output.cpp output_snapshot.cpp result_folder.cpp xdmf.cpp run.cpp scene_body.cpp simulation.cpp simulation_state.cpp)
add_library(mpsquake::sim ALIAS mpsquake_sim)
mpsquake_target_defaults(mpsquake_sim)
target_link_libraries(mpsquake_sim PUBLIC mpsquake_kernels
                      PRIVATE tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES})
target_include_directories(mpsquake_sim SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(mpsquake_sim PRIVATE ${HDF5_C_DEFINITIONS})
set_target_properties(mpsquake_sim PROPERTIES EXPORT_NAME sim)
# the code revision recorded in result files (at configure time)
find_package(Git QUIET)
set(MPSQUAKE_REVISION "unknown")
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE MPSQUAKE_REVISION
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
set_source_files_properties(run.cpp PROPERTIES COMPILE_DEFINITIONS
                            "MPSQUAKE_REVISION=\"${MPSQUAKE_REVISION}\"")

find_package(CLI11 REQUIRED)
add_executable(mpsquake main.cpp)
mpsquake_target_defaults(mpsquake)
target_link_libraries(mpsquake PRIVATE mpsquake_sim CLI11::CLI11)
target_compile_definitions(mpsquake PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
