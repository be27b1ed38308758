#include "analysis/io/detail/xdmf.hpp"

#include "analysis/io/detail/text.hpp"

#include <cstdio>

namespace fl::io::detail {

namespace {

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

std::string frame_name(std::size_t i) {
  char b[32];
  std::snprintf(b, sizeof b, "%06zu", i);
  return b;
}

/// A DataItem pointing at dataset `path` (below the file's root) of the run file `h5`.
std::string item(const std::string& h5, const std::string& path, const std::string& dims, const char* type,
                 int precision) {
  return "          <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" + path + "</DataItem>\n";
}

std::string attribute(const char* name, bool vector, const char* center, const std::string& data) {
  return std::string("        <Attribute Name=\"") + name + "\" AttributeType=\"" + (vector ? "Vector" : "Scalar") +
         "\" Center=\"" + center + "\">\n" + data + "        </Attribute>\n";
}

std::string time_line(double t) {
  std::string x = "        <Time Value=\"";
  append_number(x, t);
  return x + "\"/>\n";
}

std::string particle_grid(const std::string& h5, const FrameRecord& f, std::size_t i) {
  const std::string name = frame_name(i), base = "/frames/" + name + "/";
  const std::string n = std::to_string(f.n), n3 = n + " 3";
  const auto node = [&](const char* ds, bool vector, const char* type, int precision) {
    return attribute(ds, vector, "Node", item(h5, base + ds, vector ? n3 : n, type, precision));
  };
  std::string x = "      <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n" + time_line(f.time);
  x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"1\" NodesPerElement=\"" + n + "\"/>\n";
  x += "        <Geometry GeometryType=\"XYZ\">\n" + item(h5, base + "position", n3, "Float", 8) +
       "        </Geometry>\n";
  x += node("id", false, "Int", 8);
  x += node("diameter", false, "Float", 8);
  x += node("mass", false, "Float", 8);
  x += node("velocity", true, "Float", 8);
  if (f.omega) x += node("angular_velocity", true, "Float", 8);
  if (f.material) x += node("material", false, "Int", 4);
  if (f.force) x += node("force", true, "Float", 8);
  if (f.contacts) x += node("contacts", false, "Int", 4);
  return x + "      </Grid>\n";
}

std::string wall_grid(const std::string& h5, const FrameRecord& f, std::size_t i) {
  const std::string name = frame_name(i), base = "/frames/" + name + "/walls/";
  const std::string t = std::to_string(f.wall_triangles);
  std::string x = "      <Grid Name=\"walls " + name + "\" GridType=\"Uniform\">\n" + time_line(f.time);
  x += "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" + t + "\">\n" +
       item(h5, base + "triangles", t + " 3", "Int", 4) + "        </Topology>\n";
  x += "        <Geometry GeometryType=\"XYZ\">\n" +
       item(h5, base + "vertices", std::to_string(f.wall_vertices) + " 3", "Float", 8) + "        </Geometry>\n";
  x += attribute("wall", false, "Cell", item(h5, base + "wall", t, "Int", 4));
  return x + "      </Grid>\n";
}

}  // namespace

std::string xdmf_text(const std::string& h5_name, const std::vector<FrameRecord>& frames) {
  const std::string h5 = xml_escape(h5_name);
  std::string x = "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n";
  x += "  <Domain>\n    <Grid Name=\"frames\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  bool walls = false;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    x += particle_grid(h5, frames[i], i);
    walls = walls || frames[i].wall_triangles > 0;
  }
  x += "    </Grid>\n";
  if (walls) {
    x += "    <Grid Name=\"walls\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (frames[i].wall_triangles > 0) x += wall_grid(h5, frames[i], i);
    x += "    </Grid>\n";
  }
  return x + "  </Domain>\n</Xdmf>\n";
}

}  // namespace fl::io::detail
