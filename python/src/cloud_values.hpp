// python/src/cloud_values.hpp - the typed columns of the cloud model (tframe/cloud.hpp)
// as numpy arrays, shared by the PLY bindings (module.cpp) and the PCD ones (clouds.cpp).
#pragma once

#include <string>

#include "common.hpp"
#include "tframe/cloud.hpp"

namespace tframe_py {

/// The numpy dtype name of a cloud type ("int8" ... "float64").
const char* numpy_name(tframe::cloud::Type t);
/// Header text (a name, a comment) as a str; bytes that are not UTF-8 as lone
/// surrogates ('surrogateescape'), which header_bytes turns back into the bytes.
py::str header_str(const std::string& s);
std::string header_bytes(py::handle h);
/// A column's values as a 1-D array that owns them (moved, not copied).
py::array values_array(tframe::cloud::Values&& values);
/// The cloud type of a numpy dtype in either byte order (int64 and uint64 only if wide:
/// PCD has them, PLY not); a TypeError naming `what`.
tframe::cloud::Type ply_type(const py::dtype& d, const std::string& what, bool wide = false);
/// The values of a 1-D array (any stride, either byte order) as type t, native order.
tframe::cloud::Values to_values(const py::array& a, tframe::cloud::Type t);

}  // namespace tframe_py

namespace tframe_py {
/// tframe.read_pcd, tframe.write_pcd (python/src/clouds.cpp).
void bind_clouds(py::module_& m);
}  // namespace tframe_py
