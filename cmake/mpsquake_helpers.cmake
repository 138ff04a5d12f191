# Compiler settings shared by every mpsquake target.
#
# -ffp-contract=off: no silent a*b+c -> fma contraction. The SIMD kernels and
# their scalar twins then perform the same IEEE operations in the same order,
# and the bond force computed from either end is bitwise the negation of the
# other (see kernels/elastic_body.hpp and kernels/pair_terms.hpp).
add_library(mpsquake_warnings INTERFACE)
target_compile_options(mpsquake_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
add_library(mpsquake_fp INTERFACE)
target_compile_options(mpsquake_fp INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

function(mpsquake_target_defaults tgt)
  target_compile_features(${tgt} PUBLIC cxx_std_20)
  set_target_properties(${tgt} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(${tgt} PRIVATE $<BUILD_INTERFACE:mpsquake_warnings> $<BUILD_INTERFACE:mpsquake_fp>)
endfunction()
