# The Python module's tests (pytest, Debian's python3-pytest), label python:
# run by the release suite (scripts/test-all.sh), not by the sanitizer presets
# (an instrumented module does not load into an uninstrumented Python).
if(TARGET mpsquake_python)
  add_test(NAME python_module
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider --durations=5 ${CMAKE_CURRENT_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_module PROPERTIES LABELS "python" TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPSQUAKE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPSQUAKE_PROGRAM=$<TARGET_FILE:mpsquake>")
  if(MPSQUAKE_INSTALL)
    # the package installed (component python) into a fresh prefix imports from there
    add_test(NAME python_install
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${PROJECT_BINARY_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/install ${MPSQUAKE_PYTHON_INSTALL_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_install PROPERTIES LABELS "python" TIMEOUT 120)
  endif()
  # the examples of examples/python run clean (small sizes, D = 2.5 m: 13 s
  # together on the idle 2-core VM, up to 47 s when it is loaded)
  add_test(NAME python_examples
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_examples.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/examples)
  set_tests_properties(python_examples PROPERTIES LABELS "python" TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
