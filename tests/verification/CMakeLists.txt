# Verification against exact answers (label "verification"; the heavier
# cases, > 20 s, also carry "long"; verification_cantilever_40D, ~2 min, is
# "long" only). Scenes: kernels/verification/*.cpp; references: tests/support/exact.
mpsquake_add_test(NAME verification_wave_speeds LABELS verification
                  SOURCES test_wave_speeds.cpp TIMEOUT 120)

mpsquake_add_test(NAME verification_dispersion LABELS verification
                  SOURCES test_dispersion.cpp TIMEOUT 120)
if(TARGET mpsquake_exact)
  mpsquake_add_test(NAME verification_rayleigh LABELS verification
                    SOURCES test_rayleigh.cpp TIMEOUT 120)
  mpsquake_add_test(NAME verification_surface_correction LABELS verification
                    SOURCES test_surface_correction.cpp TIMEOUT 300)
  mpsquake_add_test(NAME verification_cantilever LABELS verification long
                    SOURCES test_cantilever.cpp TIMEOUT 300)
  mpsquake_add_test(NAME verification_cantilever_re31 LABELS verification long
                    SOURCES test_cantilever_re31.cpp TIMEOUT 600)
  mpsquake_add_test(NAME verification_cantilever_40D LABELS long
                    SOURCES test_cantilever_40D.cpp TIMEOUT 900)
  mpsquake_add_test(NAME verification_column_1d LABELS verification
                    SOURCES test_column_1d.cpp TIMEOUT 300)
  mpsquake_add_test(NAME verification_viscous_boundary LABELS verification
                    SOURCES test_viscous_boundary.cpp TIMEOUT 300)
  mpsquake_add_test(NAME verification_column_bond LABELS verification long
                    SOURCES test_column_bond.cpp TIMEOUT 600)
  find_package(Eigen3 REQUIRED NO_MODULE)
  target_link_libraries(verification_column_1d PRIVATE Eigen3::Eigen)
  target_link_libraries(verification_column_bond PRIVATE Eigen3::Eigen)
else()
  message(WARNING "tests/support/exact.cpp missing: Rayleigh and cantilever verification skipped")
endif()
