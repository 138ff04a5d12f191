include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_targets mpsquake_kernels)
if(MPSQUAKE_BUILD_SIM)
  list(APPEND _targets mpsquake_sim mpsquake_capi)
endif()
install(TARGETS ${_targets} EXPORT mpsquakeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/mpsquake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET mpsquake)
  install(TARGETS mpsquake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # the plot scripts the program calls, where it looks for them (sim/CMakeLists.txt)
  install(PROGRAMS ${MPSQUAKE_PLOT_SCRIPTS} DESTINATION ${MPSQUAKE_SCRIPTS_DIR})
endif()
install(EXPORT mpsquakeTargets NAMESPACE mpsquake:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpsquake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mpsquakeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mpsquakeConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpsquake)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mpsquakeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mpsquakeConfig.cmake ${PROJECT_BINARY_DIR}/mpsquakeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mpsquake)
if(TARGET mpsquake_capi)
  # the C API's pkg-config file (sim/capi/CMakeLists.txt)
  install(FILES ${PROJECT_BINARY_DIR}/mpsquake.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
