# Failure and collapse (issue 4): kernel tests (unit), the sliding block and
# the centrifuge case at reduced size (verification), hard cases (long).
# Each test is added only once its source exists, so the tree builds while
# the pieces arrive.
function(_mpsquake_failure_test name labels timeout)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    mpsquake_add_test(NAME failure_${name} LABELS ${labels} SOURCES ${name}.cpp TIMEOUT ${timeout})
    target_compile_definitions(failure_${name} PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()
_mpsquake_failure_test(test_newmark unit 60)
_mpsquake_failure_test(test_failure_kernels unit 120)
_mpsquake_failure_test(test_contacts unit 120)
_mpsquake_failure_test(test_sliding_block verification 600)
_mpsquake_failure_test(test_centrifuge verification 1200)
_mpsquake_failure_test(test_biaxial verification 300)
# The case as shipped (D = 0.5 m) is the hidden Catch test "[.long]" of
# failure_test_centrifuge: 2.5e9 particle-steps, 8 to 20 minutes on the 2-core
# machine, too long for CI; run it by hand:
#   build/release/tests/failure/failure_test_centrifuge "[.long]"
# (its figures: bench/results/epyc-2c-avx512/2026-12-16-centrifuge/README.md).
_mpsquake_failure_test(test_hard_cases "verification;long" 1200)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_collapse.sh)
  add_test(NAME failure_plot_collapse
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_collapse.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(failure_plot_collapse PROPERTIES LABELS unit TIMEOUT 120)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_biaxial.sh)
  add_test(NAME failure_plot_biaxial
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_biaxial.sh $<TARGET_FILE:mpsquake>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(failure_plot_biaxial PROPERTIES LABELS unit TIMEOUT 120)
endif()
