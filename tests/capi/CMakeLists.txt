# The C API from C (include/mpsquake/mpsquake.h, libmpsquake.so).
if(NOT TARGET mpsquake_capi)
  return()
endif()
enable_language(C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# the sanitizer presets set CMAKE_CXX_FLAGS only: the C tests get them too
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,]+")
  string(APPEND CMAKE_C_FLAGS " ${CMAKE_MATCH_0} -fno-omit-frame-pointer")
endif()
add_executable(test_capi test_capi.c)
target_link_libraries(test_capi PRIVATE mpsquake_capi Threads::Threads m)
target_compile_options(test_capi PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
# OUT_DIR is emptied first: the test writes result files there
set(_out ${CMAKE_CURRENT_BINARY_DIR}/capi_unit_out)
add_test(NAME capi_unit COMMAND sh -c "rm -rf '${_out}' && exec '$<TARGET_FILE:test_capi>' '${PROJECT_SOURCE_DIR}' '${_out}'")
set_tests_properties(capi_unit PROPERTIES LABELS "unit;hostile" TIMEOUT 120)

# no global state: two handles on two host threads = each alone, bitwise
add_executable(test_capi_threads test_capi_threads.c)
target_link_libraries(test_capi_threads PRIVATE mpsquake_capi Threads::Threads m)
target_compile_options(test_capi_threads PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
add_test(NAME capi_threads COMMAND test_capi_threads ${PROJECT_SOURCE_DIR})
set_tests_properties(capi_threads PROPERTIES LABELS "unit" TIMEOUT 300)

# under the tsan preset: oneTBB's uninstrumented scheduler only (tsan.supp)
set_tests_properties(capi_unit capi_threads PROPERTIES ENVIRONMENT
                     "TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp halt_on_error=1")

# the ABI surface: SONAME, only mpsq_* exported, all of the header's
add_test(NAME capi_exports COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh $<TARGET_FILE:mpsquake_capi>)
set_tests_properties(capi_exports PROPERTIES LABELS "unit" TIMEOUT 60)
