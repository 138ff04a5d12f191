# calculix_pipeline (labels long;calculix): the CalculiX finite-element
# reference of bench/calculix end to end on its coarse, short variant
# (h = 16 m, 1.0 s, ~1,300 nodes, 1,000 implicit increments; 1-2 min of
# ccx on one core): deck, ccx, extraction, and bench/compare/
# compare_receivers.py against the shared FEM reference (h = 2 m, lumped
# mass) over [0, 1] s. Skipped (exit 77) when ccx is not installed.
#
# NRMSE bounds, per receiver, both components. What the coarse model gives
# (ccx 2.20, consistent mass, recorded in bench/results/epyc-2c-avx512/2026-12-14-calculix/README.md):
#   slope-top 54 / 44 %, crest 17 / 7 %, mid-face 24 / 26 %, toe 3.6 / 2.2 %,
#   plain 1.3 / 0.7 %  (ax / ay).
# The slope receivers are far from converged at 16 m (4.6 elements per S
# wavelength of the soft layer at 8 Hz; consistent mass leads in phase), so
# they get loose bounds, about 1.4 times the figures above: they still catch
# output that is zero (100 %) or of the wrong sign (~200 %). The toe and the
# plain see a nearly 1D column of stiff ground and are converged to a few
# per cent already, so they get tight bounds that catch every broken
# pipeline tried (this run with one change, ccx, NRMSE plain ax / toe ax):
#   input sign flipped (--input-scale -1)   200 % / 200 %
#   no base dashpots (--no-dashpots)        144 % / 106 %
#   no Rayleigh damping (--damping 0)        14 % /  15 %  (also fails slope-top, crest)
#   no input (--input-scale 0: zero output) 100 % / 100 %
# Bounds: slope-top 75 %, crest 25 %, mid-face 35 %, toe 5 %, plain 3 %.
set(MPSQUAKE_CALCULIX_REFERENCE "${PROJECT_SOURCE_DIR}/tests/data/refs/wave-slope-uniform5_fem-h2.csv"
    CACHE FILEPATH "FEM reference receiver CSV the calculix_pipeline test compares against")

add_test(NAME calculix_pipeline
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pipeline.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/pipeline ${MPSQUAKE_CALCULIX_REFERENCE} 16 1.0
                 --bound slope-top=0.75 --bound crest=0.25 --bound mid-face=0.35
                 --bound toe=0.05 --bound plain=0.03)
set_tests_properties(calculix_pipeline PROPERTIES LABELS "long;calculix" TIMEOUT 900
                     SKIP_RETURN_CODE 77)
