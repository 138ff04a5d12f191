# bench/campaign: the cost of a campaign's checkpoint (checkpoint.cpp);
# throughput.py measures whole campaigns against one-by-one runs.
add_executable(mpsquake_checkpoint_bench checkpoint.cpp)
mpsquake_target_defaults(mpsquake_checkpoint_bench)
target_link_libraries(mpsquake_checkpoint_bench PRIVATE mpsquake_sim)
target_compile_definitions(mpsquake_checkpoint_bench PRIVATE MPSQUAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
