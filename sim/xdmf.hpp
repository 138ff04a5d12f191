// sim/xdmf.hpp: the XDMF (.xmf) text that lets ParaView read a result
// file's snapshots (private to sim/; docs/result-files.md).
#pragma once
#include <cstddef>
#include <cstdio>
#include <span>
#include <string>

namespace mpsquake {

/// The name of snapshot k in /snapshots ("000000", ...).
inline std::string snapshot_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}

/// The XDMF 2 document naming, for each snapshot time, the datasets of
/// /snapshots/<k> in the HDF5 file `h5` (its name beside the .xmf): the
/// particles as a polyvertex of `particles` points, geometry xyz, and the
/// float32 `fields`, the particles' id, material, x0, y0. `broken`: per
/// snapshot the number of broken bonds in /snapshots/<k>/broken (-1: no
/// such dataset); when any snapshot has one, a second temporal collection
/// "broken bonds" draws them as a Polyline over /particles/xyz0.
std::string xdmf_text(const std::string& h5, std::size_t particles, std::span<const double> times,
                      std::span<const char* const> fields, std::span<const long long> broken = {});

}  // namespace mpsquake
