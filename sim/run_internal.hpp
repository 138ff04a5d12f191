// sim/run_internal.hpp: shared pieces of run.cpp and simulation.cpp.
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mpsquake/sim/run.hpp"

namespace mpsquake::detail {

/// "42 s" or "3m05s".
std::string fmt_time(double seconds);

/// The result files of a run of `sc` into `dir`: the run's description
/// and the real particles `real` (storage indices, in identity order).
template <class Real>
std::unique_ptr<result_writer> open_result_writer(const scene& sc, std::shared_ptr<result_folder> dir,
                                                  const model<Real>& m, const std::string& kernels,
                                                  unsigned threads, double dt, double dt_limit,
                                                  const std::vector<receiver_point>& rpts,
                                                  const std::vector<std::size_t>& real,
                                                  const std::string& receiver_filter);

}  // namespace mpsquake::detail
