// sim/accelerogram_file.hpp: reading the samples of an accelerogram file
// (two columns or PEER NGA AT2; the format is described in sim/motion.cpp).
// Internal to the simulation layer: read_accelerogram (mpsquake/sim/motion.hpp)
// turns the samples into a motion.
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "mpsquake/sim/motion.hpp"

namespace mpsquake::detail {

/// The samples of a file, acceleration in the file's units.
struct accelerogram_samples {
  std::vector<double> t, a;
  bool at2 = false;  ///< read as PEER AT2 (values in g)
};

/// Reads the samples of `path` (format: automatic, columns or AT2). Throws
/// std::runtime_error naming the file, the line and what was expected.
accelerogram_samples read_accelerogram_samples(const std::string& path, accelerogram_format format);

/// A number as the messages print it (ostream's default form).
inline std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace mpsquake::detail
