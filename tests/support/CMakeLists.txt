mpsquake_add_test(NAME test_exact LABELS unit SOURCES test_exact.cpp)
