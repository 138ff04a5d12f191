# The mpsquake program end to end (label unit: a few seconds).
if(TARGET mpsquake)
  add_test(NAME cli_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:mpsquake>
                                ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_run PROPERTIES LABELS "unit;hostile" TIMEOUT 600)
  # refusals before work: absurd sizes, deep receivers, bad AT2 headers, and
  # SIGTERM in the static stage (tests/cli/test_refusals.sh)
  add_test(NAME cli_refusals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_refusals.sh
                                     $<TARGET_FILE:mpsquake> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_refusals PROPERTIES LABELS "unit;hostile" TIMEOUT 300)
  # --version, the help without arguments, --threads, the MPSQUAKE_ISA cap
  add_test(NAME cli_options COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_options.sh
                                    $<TARGET_FILE:mpsquake> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_options PROPERTIES LABELS "unit;hostile" TIMEOUT 300)
endif()

# The shipped cases (wave slope D = 4 m, centrifuge D = 2 m, 1-D column)
# against tests/data/bitwise_baseline.txt: receivers, stage report and
# snapshots bit for bit (scripts/bitwise_hashes.py, about 40 s on 2 cores).
# A change that moves a bit on purpose re-records the baseline and says why
# in its header.
if(TARGET mpsquake)
  add_test(NAME cli_bitwise_baseline
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/bitwise_hashes.py $<TARGET_FILE:mpsquake>
                   --check ${PROJECT_SOURCE_DIR}/tests/data/bitwise_baseline.txt)
  set_tests_properties(cli_bitwise_baseline PROPERTIES LABELS "verification;long" TIMEOUT 900)
endif()

# Hostile cases of the result directory (tests/cli/test_hostile_out.sh): a
# second run into a busy folder (HDF5 locking on and off), reruns with and
# without --overwrite, bad --out and scene paths, signals at several moments,
# a full disk (a 300 kB tmpfs where mounting is allowed). About 30 s.
if(TARGET mpsquake)
  add_test(NAME cli_hostile_out COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_out.sh $<TARGET_FILE:mpsquake>
                                ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_hostile_out PROPERTIES LABELS "unit;hostile" TIMEOUT 900)
endif()

# Campaigns end to end (tests/cli/test_campaign.sh, about a minute): resume
# after kill -9 at random moments and after SIGINT, shards merged, 3 MPI
# ranks (when built with MPI), refusals, a motion axis with time series,
# NRMSE and --report. Every store is compared row by row with one run.
if(TARGET mpsquake)
  add_test(NAME cli_campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign.sh $<TARGET_FILE:mpsquake>
                             ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_campaign PROPERTIES LABELS "campaign" TIMEOUT 900)
endif()

# Calibration end to end (tests/cli/test_calibrate.sh, about 30 s): a
# collapse-stage target met and consistent, its rerun replayed from the
# store, NLopt recovering two values of a block, bad files.
if(TARGET mpsquake)
  add_test(NAME cli_calibrate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_calibrate.sh $<TARGET_FILE:mpsquake>
                              ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_calibrate PROPERTIES LABELS "campaign" TIMEOUT 900)
endif()
