# libmpsquake.so.1: the C API (include/mpsquake/mpsquake.h) over the
# simulation layer, as a versioned shared library exporting only mpsq_*
# (hidden visibility for its own code, a version script for the static
# C++ libraries linked into it).
add_library(mpsquake_capi SHARED capi.cpp)
add_library(mpsquake::capi ALIAS mpsquake_capi)
mpsquake_target_defaults(mpsquake_capi)
target_link_libraries(mpsquake_capi PRIVATE mpsquake_sim)
target_include_directories(mpsquake_capi PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(mpsquake_capi PRIVATE MPSQUAKE_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(mpsquake_capi PROPERTIES OUTPUT_NAME mpsquake EXPORT_NAME capi
                      VERSION ${PROJECT_VERSION} SOVERSION 1
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpsquake.map)
target_link_options(mpsquake_capi PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/mpsquake.map")
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")  # a sanitizer's runtime comes with the program
  target_link_options(mpsquake_capi PRIVATE "LINKER:--no-undefined")
endif()
# pkg-config: mpsquake.pc, relative to its own folder (the prefix may move)
include(GNUInstallDirs)
file(RELATIVE_PATH MPSQ_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" MPSQ_PC_TO_PREFIX "${MPSQ_PC_TO_PREFIX}")
configure_file(mpsquake.pc.in ${PROJECT_BINARY_DIR}/mpsquake.pc @ONLY)
