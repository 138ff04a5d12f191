# The library as a dependency: installed package (find_package) and
# subdirectory (add_subdirectory), the kernels without the simulation layer.
if(MPSQUAKE_INSTALL)
  add_test(NAME package_find_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh find_package ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fp)
  set_tests_properties(package_find_package PROPERTIES LABELS "package" TIMEOUT 600)
  # installed, moved elsewhere, then used: consumers and the program (plots)
  if(TARGET mpsquake)
    add_test(NAME package_relocate
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/relocate.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/relocate)
    set_tests_properties(package_relocate PROPERTIES LABELS "package" TIMEOUT 600)
  endif()
endif()
add_test(NAME package_add_subdirectory
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh add_subdirectory ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/as)
set_tests_properties(package_add_subdirectory PROPERTIES LABELS "package" TIMEOUT 900)
