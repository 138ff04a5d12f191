// sim/run_internal.hpp: shared pieces of run.cpp and run_failure.cpp.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "mpsquake/sim/run.hpp"

namespace mpsquake::detail {

/// "42 s" or "3m05s".
std::string fmt_time(double seconds);

/// The result files of a run of `sc` into opt.out: the run's description
/// and the real particles `real` (storage indices, in identity order).
template <class Real>
std::unique_ptr<result_writer> open_result_writer(const scene& sc, const run_options& opt,
                                                  const model<Real>& m, const std::string& kernels,
                                                  unsigned threads, double dt, double dt_limit,
                                                  const std::vector<receiver_point>& rpts,
                                                  const std::vector<std::size_t>& real);

/// A scene with failure, gravity or a container (sim/run_failure.cpp).
template <class Real>
run_result run_failure_typed(const scene& sc, const run_options& opt);

}  // namespace mpsquake::detail
