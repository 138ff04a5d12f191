# mpsquake._core: the Python module (pybind11, Debian's pybind11-dev) for
# /usr/bin/python3, with the pure-Python package part in python/mpsquake/.
# Built into build/<preset>/python/mpsquake/ (PYTHONPATH=build/release/python),
# installed into the prefix's site/dist-packages folder (MPSQUAKE_PYTHON_INSTALL_DIR).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
find_package(Python3 COMPONENTS Interpreter Development QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  set(_missing)
  if(NOT Python3_FOUND)
    list(APPEND _missing "${Python3_EXECUTABLE} with its headers (python3-dev)")
  endif()
  if(NOT pybind11_FOUND)
    list(APPEND _missing "pybind11 (pybind11-dev)")
  endif()
  list(JOIN _missing " and " _missing)
  message(STATUS "mpsquake: the Python module is not built: ${_missing} not found "
                 "(bash scripts/deps.sh installs them)")
  return()
endif()
message(STATUS "mpsquake: the Python module for ${Python3_EXECUTABLE} ${Python3_VERSION}, pybind11 ${pybind11_VERSION}")

set(_pkg ${PROJECT_BINARY_DIR}/python/mpsquake)
pybind11_add_module(mpsquake_python module.cpp campaigns.cpp)
mpsquake_target_defaults(mpsquake_python)
target_link_libraries(mpsquake_python PRIVATE mpsquake_sim)
target_compile_definitions(mpsquake_python PRIVATE MPSQUAKE_VERSION="${PROJECT_VERSION}")
set_target_properties(mpsquake_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${_pkg})
# the package's Python files beside the module in the build tree (copied
# whenever they change: building mpsquake_python brings them)
set(MPSQUAKE_PYTHON_FILES __init__.py __init__.pyi py.typed)
set(_copies)
foreach(_f IN LISTS MPSQUAKE_PYTHON_FILES)
  add_custom_command(OUTPUT ${_pkg}/${_f} DEPENDS ${PROJECT_SOURCE_DIR}/python/mpsquake/${_f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/python/mpsquake/${_f} ${_pkg}/${_f})
  list(APPEND _copies ${_pkg}/${_f})
endforeach()
add_custom_target(mpsquake_python_files ALL DEPENDS ${_copies})
add_dependencies(mpsquake_python mpsquake_python_files)

# Installed into lib/python3.X/dist-packages (Debian's Python) or site-packages
# (others), relative to the prefix so the installed tree can be moved.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; print('dist-packages' if 'posix_local' in sysconfig.get_scheme_names() else 'site-packages')"
  OUTPUT_VARIABLE _sp OUTPUT_STRIP_TRAILING_WHITESPACE)
set(MPSQUAKE_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_sp}
    CACHE STRING "where the mpsquake Python package is installed, relative to the prefix")
if(MPSQUAKE_INSTALL)
  install(TARGETS mpsquake_python LIBRARY DESTINATION ${MPSQUAKE_PYTHON_INSTALL_DIR}/mpsquake COMPONENT python)
  list(TRANSFORM MPSQUAKE_PYTHON_FILES PREPEND ${PROJECT_SOURCE_DIR}/python/mpsquake/ OUTPUT_VARIABLE _files)
  install(FILES ${_files} DESTINATION ${MPSQUAKE_PYTHON_INSTALL_DIR}/mpsquake COMPONENT python)
endif()
