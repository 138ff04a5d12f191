// sim/xdmf.cpp: the XDMF description of a result file's snapshots (see
// sim/xdmf.hpp, docs/result-files.md).
#include "xdmf.hpp"

#include <cstdio>

namespace mpsquake {

std::string xdmf_text(const std::string& h5, std::size_t particles, std::span<const double> times,
                      std::span<const char* const> fields) {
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
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace mpsquake
