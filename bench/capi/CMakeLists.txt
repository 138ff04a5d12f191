# bench_capi: a step through the C API against the direct C++ call; two
# handles on two threads (bench/results/epyc-2c-avx512/2026-12-22-capi/).
add_executable(bench_capi bench_capi.cpp)
mpsquake_target_defaults(bench_capi)
target_link_libraries(bench_capi PRIVATE mpsquake_sim mpsquake_capi Threads::Threads)
target_compile_definitions(bench_capi PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
