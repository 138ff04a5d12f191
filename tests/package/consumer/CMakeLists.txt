# A downstream project using mpsquake either as an installed package
# (-DUSE_FIND_PACKAGE=ON, CMAKE_PREFIX_PATH pointing at the install) or as a
# subdirectory (-DMPSQUAKE_SOURCE=/path/to/mpsquake); with -DUSE_SIM=ON also
# a program on the simulation layer (mpsquake::sim and its dependencies).
cmake_minimum_required(VERSION 3.25)
project(mpsquake_consumer LANGUAGES CXX)
option(USE_FIND_PACKAGE "find_package(mpsquake) instead of add_subdirectory" ON)
option(USE_SIM "also build consumer_sim on mpsquake::sim" OFF)
# with C enabled the package finds HDF5 through FindHDF5, without it by the
# library alone (mpsquakeConfig.cmake): both are tested (tests/package/relocate.sh)
option(ENABLE_C "enable the C language before find_package(mpsquake)" OFF)
if(ENABLE_C)
  enable_language(C)
endif()
if(USE_FIND_PACKAGE)
  find_package(mpsquake 0.1 REQUIRED)
else()
  add_subdirectory(${MPSQUAKE_SOURCE} mpsquake)
endif()
add_executable(consumer consumer.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
# the kernels alone, without the simulation layer
target_link_libraries(consumer PRIVATE mpsquake::kernels)
if(USE_SIM)
  add_executable(consumer_sim consumer_sim.cpp)
  target_compile_features(consumer_sim PRIVATE cxx_std_20)
  target_link_libraries(consumer_sim PRIVATE mpsquake::sim)
endif()
# the C API through the CMake package (with C enabled): mpsquake::capi
if(ENABLE_C AND TARGET mpsquake::capi)
  add_executable(consumer_capi consumer_c.c)
  target_link_libraries(consumer_capi PRIVATE mpsquake::capi)
endif()
