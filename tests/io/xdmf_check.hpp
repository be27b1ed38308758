// Test helper: parse a run file's XDMF sidecar (Boost.PropertyTree's XML parser) and resolve every
// DataItem the way an XDMF reader does — `FILE:/path`, FILE relative to the sidecar's directory —
// against the HDF5 file itself: the dataset must exist with the dimensions the DataItem states.
#pragma once

#include <hdf5.h>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace fl::test {

struct XdmfItem {
  std::string grid;     ///< the enclosing grid's Name
  std::string file;     ///< as written (before ':')
  std::string dataset;  ///< after ':'
  std::vector<hsize_t> dims;
};

inline std::vector<hsize_t> parse_dims(const std::string& s) {
  std::istringstream in(s);
  std::vector<hsize_t> d;
  for (hsize_t v = 0; in >> v;) d.push_back(v);
  return d;
}

/// Every DataItem below `node`, with the name of the innermost grid around it.
inline void collect_items(const boost::property_tree::ptree& node, const std::string& grid,
                          std::vector<XdmfItem>& out) {
  for (const auto& [tag, child] : node) {
    if (tag == "DataItem") {
      const std::string text = child.get_value<std::string>();
      const auto colon = text.find(':');
      out.push_back({grid, text.substr(0, colon), colon == std::string::npos ? "" : text.substr(colon + 1),
                     parse_dims(child.get<std::string>("<xmlattr>.Dimensions", ""))});
    } else if (tag != "<xmlattr>") {
      collect_items(child, tag == "Grid" ? child.get<std::string>("<xmlattr>.Name", grid) : grid, out);
    }
  }
}

/// The dimensions of dataset `name` in `h5` (empty when it does not exist).
inline std::vector<hsize_t> dataset_dims(const std::filesystem::path& h5, const std::string& name) {
  const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  std::vector<hsize_t> dims;
  if (H5Lexists(f, name.c_str(), H5P_DEFAULT) > 0) {
    const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
    const hid_t s = H5Dget_space(d);
    dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    H5Sclose(s);
    H5Dclose(d);
  }
  H5Fclose(f);
  return dims;
}

/// Parse the sidecar, check each reference is a bare relative file name that resolves next to the
/// sidecar to a dataset of the stated dimensions; returns the items (for further checks).
inline std::vector<XdmfItem> check_xdmf(const std::filesystem::path& xdmf) {
  boost::property_tree::ptree tree;
  boost::property_tree::read_xml(xdmf.string(), tree);
  std::vector<XdmfItem> items;
  collect_items(tree.get_child("Xdmf"), "", items);
  for (const XdmfItem& it : items) {
    SCOPED_TRACE(it.file + ":" + it.dataset);
    EXPECT_FALSE(std::filesystem::path(it.file).is_absolute());
    EXPECT_EQ(std::filesystem::path(it.file).filename().string(), it.file) << "a bare file name";
    const auto h5 = xdmf.parent_path() / it.file;
    EXPECT_TRUE(std::filesystem::exists(h5));
    EXPECT_EQ(dataset_dims(h5, it.dataset), it.dims);
  }
  return items;
}

}  // namespace fl::test
