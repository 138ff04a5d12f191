// sim/xdmf.cpp: the XDMF description of a result file's snapshots (see
// sim/xdmf.hpp, docs/result-files.md).
#include "xdmf.hpp"

#include <cstdio>

namespace mpsquake {

namespace {

std::string time_text(double t) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", t);
  return b;
}

// The broken bonds of every snapshot as line segments between the
// reference positions of their two particles (/particles/xyz0): in ParaView
// the failure line in the undeformed body, as a geotechnical engineer reads
// it. A snapshot without broken bonds gets one zero-length segment at
// particle 0 (an inline item): not every XDMF reader takes an empty
// topology. Empty when no snapshot has a broken dataset (no failure).
std::string broken_bonds_collection(const std::string& h5, std::size_t particles,
                                    std::span<const double> times, std::span<const long long> broken) {
  bool any = false;
  for (long long b : broken) any = any || b >= 0;
  if (!any || broken.size() != times.size()) return {};
  const std::string nn = std::to_string(particles);
  std::string x = "    <Grid Name=\"broken bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < times.size(); ++k) {
    const long long pairs = broken[k] < 0 ? 0 : broken[k];
    const std::string np = std::to_string(pairs > 0 ? pairs : 1);
    const std::string conn =
        pairs > 0 ? "<DataItem Dimensions=\"" + np + " 2\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" +
                        h5 + ":/snapshots/" + snapshot_name(k) + "/broken</DataItem>"
                  : std::string("<DataItem Dimensions=\"1 2\" NumberType=\"Int\" Precision=\"4\" Format=\"XML\">0 0</DataItem>");
    x += "    <Grid Name=\"broken_" + snapshot_name(k) + "\" GridType=\"Uniform\">\n";
    x += "      <Time Value=\"" + time_text(times[k]) + "\"/>\n";
    x += "      <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + np +
         "\" NodesPerElement=\"2\">\n        " + conn + "\n      </Topology>\n";
    x += "      <Geometry GeometryType=\"XYZ\">\n        <DataItem Dimensions=\"" + nn +
         " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + h5 +
         ":/particles/xyz0</DataItem>\n      </Geometry>\n";
    x += "    </Grid>\n";
  }
  return x + "    </Grid>\n";
}

}  // namespace

std::string xdmf_text(const std::string& h5, std::size_t particles, std::span<const double> times,
                      std::span<const char* const> fields, std::span<const long long> broken) {
  const std::string nn = std::to_string(particles);
  auto item = [&](const std::string& dims_text, const char* number_type, int precision,
                  const std::string& path) {
    return "<DataItem Dimensions=\"" + dims_text + "\" NumberType=\"" + number_type +
           "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" + path +
           "</DataItem>";
  };
  auto attribute = [&](const char* name, const std::string& data) {
    return std::string("      <Attribute Name=\"") + name +
           "\" AttributeType=\"Scalar\" Center=\"Node\">\n        " + data + "\n      </Attribute>\n";
  };
  std::string x =
      "<?xml version=\"1.0\" ?>\n"
      "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<!-- mpsquake: the particle snapshots of " + h5 + " (docs/result-files.md) -->\n"
      "<Xdmf Version=\"2.0\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string g = "/snapshots/" + snapshot_name(k);
    char t[40];
    std::snprintf(t, sizeof t, "%.17g", times[k]);
    x += "    <Grid Name=\"" + snapshot_name(k) + "\" GridType=\"Uniform\">\n";
    x += std::string("      <Time Value=\"") + t + "\"/>\n";
    x += "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + nn +
         "\" NodesPerElement=\"1\">\n        " + item(nn, "Int", 4, "/particles/vertex") +
         "\n      </Topology>\n";
    x += "      <Geometry GeometryType=\"XYZ\">\n        " +
         item(nn + " 3", "Float", 4, g + "/xyz") + "\n      </Geometry>\n";
    for (const char* f : fields) x += attribute(f, item(nn, "Float", 4, g + "/" + f));
    x += attribute("id", item(nn, "Int", 4, "/particles/id"));
    x += attribute("material", item(nn, "Int", 4, "/particles/material"));
    x += attribute("x0", item(nn, "Float", 8, "/particles/x0"));
    x += attribute("y0", item(nn, "Float", 8, "/particles/y0"));
    x += "    </Grid>\n";
  }
  x += "    </Grid>\n";
  x += broken_bonds_collection(h5, particles, times, broken);
  x += "  </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace mpsquake
