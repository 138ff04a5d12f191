# mpsquake_sim: the thin simulation layer (the shared scenes, the run loop,
# input motions, scene files, result files) and the mpsquake program.
find_package(tomlplusplus REQUIRED)
enable_language(C)  # FindHDF5 probes with a C compiler
find_package(HDF5 REQUIRED COMPONENTS C)

add_library(mpsquake_sim scenes.cpp
            motion.cpp accelerogram_file.cpp scene_file.cpp scene/toml_reader.cpp scene/overrides.cpp
            scene/geometry_checks.cpp scene/read_lattice.cpp scene/read_materials.cpp
            scene/read_geometry.cpp scene/read_failure.cpp scene/read_base.cpp
            scene/read_motion.cpp scene/read_run.cpp scene/read_biaxial.cpp biaxial.cpp
            run_estimate.cpp output.cpp output_snapshot.cpp result_folder.cpp xdmf.cpp run.cpp scene_body.cpp simulation.cpp simulation_state.cpp
            campaign/campaign_file.cpp campaign/design.cpp campaign/store.cpp campaign/sample_run.cpp
            campaign/campaign_run.cpp campaign/campaign_report.cpp
            calibration/calibration_file.cpp calibration/search.cpp)
add_library(mpsquake::sim ALIAS mpsquake_sim)
mpsquake_target_defaults(mpsquake_sim)
# HDF5 through its imported target: the installed package then names
# hdf5::hdf5 (found again by mpsquakeConfig.cmake) instead of the absolute
# paths of libhdf5 and what it links (libcurl, libcrypto, ...).
if(NOT TARGET hdf5::hdf5)
  message(FATAL_ERROR "FindHDF5 did not define the imported target hdf5::hdf5")
endif()
# campaigns: the store (SQLite), content hashes (OpenSSL's SHA-256), Sobol
# points (Boost.Random, header-only)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Boost REQUIRED)
# calibration: NLopt's derivative-free searches (Debian's libnlopt-dev)
find_package(NLopt REQUIRED)
target_link_libraries(mpsquake_sim PUBLIC mpsquake_kernels
                      PRIVATE tomlplusplus::tomlplusplus hdf5::hdf5 SQLite::SQLite3 OpenSSL::Crypto Boost::headers NLopt::nlopt)
set_source_files_properties(campaign/campaign_file.cpp PROPERTIES COMPILE_DEFINITIONS
                            "MPSQUAKE_VERSION=\"${PROJECT_VERSION}\"")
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
add_executable(mpsquake main.cpp campaign/campaign_cli.cpp calibration/calibration_cli.cpp)
mpsquake_target_defaults(mpsquake)
target_link_libraries(mpsquake PRIVATE mpsquake_sim CLI11::CLI11)
# campaigns across machines: on when MPI is found (MPSQUAKE_MPI=OFF to build without)
find_package(MPI COMPONENTS CXX QUIET)
option(MPSQUAKE_MPI "mpirun -np N mpsquake campaign ..." ${MPI_CXX_FOUND})
if(MPSQUAKE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(mpsquake PRIVATE campaign/campaign_mpi.cpp)
  target_link_libraries(mpsquake PRIVATE MPI::MPI_CXX SQLite::SQLite3)
  target_compile_definitions(mpsquake PRIVATE MPSQUAKE_MPI=1)
  message(STATUS "mpsquake: MPI campaigns on (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "mpsquake: MPI campaigns off (no MPI found, or MPSQUAKE_MPI=OFF)")
endif()
target_compile_definitions(mpsquake PRIVATE MPSQUAKE_VERSION="${PROJECT_VERSION}"
                           MPSQUAKE_REVISION="${MPSQUAKE_REVISION}")
# The program finds its plot scripts by a path relative to its own folder
# (MPSQUAKE_SCRIPTS_FROM_BIN, by default ../share/mpsquake/scripts): installed
# (cmake/mpsquake_install.cmake), and so after the prefix is moved, or in the
# build tree, where that folder holds links to the sources' scripts (edits
# take effect without a build).
include(GNUInstallDirs)
set(MPSQUAKE_PLOT_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts/plot_receivers.py
    ${PROJECT_SOURCE_DIR}/scripts/plot_collapse.py ${PROJECT_SOURCE_DIR}/scripts/plot_campaign.py
    ${PROJECT_SOURCE_DIR}/scripts/plot_calibration.py
    ${PROJECT_SOURCE_DIR}/scripts/plot_biaxial.py CACHE INTERNAL "plot scripts the program calls")
set(MPSQUAKE_SCRIPTS_DIR ${CMAKE_INSTALL_DATADIR}/mpsquake/scripts CACHE INTERNAL "installed plot scripts")
file(RELATIVE_PATH MPSQUAKE_SCRIPTS_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${MPSQUAKE_SCRIPTS_DIR})
target_compile_definitions(mpsquake PRIVATE MPSQUAKE_SCRIPTS_FROM_BIN="${MPSQUAKE_SCRIPTS_FROM_BIN}")
set(_scripts_dir $<TARGET_FILE_DIR:mpsquake>/${MPSQUAKE_SCRIPTS_FROM_BIN})
add_custom_command(TARGET mpsquake POST_BUILD COMMAND ${CMAKE_COMMAND} -E make_directory ${_scripts_dir})
foreach(_script IN LISTS MPSQUAKE_PLOT_SCRIPTS)
  get_filename_component(_name ${_script} NAME)
  add_custom_command(TARGET mpsquake POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E create_symlink ${_script} ${_scripts_dir}/${_name})
endforeach()

# the C API: libmpsquake.so.1 (sim/capi, include/mpsquake/mpsquake.h)
add_subdirectory(capi)

# the Python module (sim/python; built when /usr/bin/python3's headers and pybind11 are found)
option(MPSQUAKE_BUILD_PYTHON "Build the Python module mpsquake (needs python3-dev, pybind11-dev)" ON)
if(MPSQUAKE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
