// python/src/clouds.cpp - PCD files (PCL's format) as numpy arrays: tframe.read_pcd and
// tframe.write_pcd, over the format-neutral cloud model (tframe/cloud.hpp, tframe/pcd.hpp).
// The arrays own the values read (moved out of the reader's columns, no copy), as
// read_ply's do.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "cloud_values.hpp"
#include "common.hpp"
#include "tframe/cloud.hpp"
#include "tframe/pcd.hpp"

namespace tframe_py {
namespace {

namespace cloud = tframe::cloud;

/// "_0", "_1", ...: the names write_pcd writes as PCD's padding field "_".
bool is_padding_name(const std::string& name) {
    return name.size() > 1 && name[0] == '_' &&
           std::all_of(name.begin() + 1, name.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

py::dict read_pcd_py(py::handle path_obj) {
    const std::string path = path_arg(path_obj, "tframe.read_pcd: path");
    cloud::Cloud c;
    {
        py::gil_scoped_release release;
        tframe::pcd::PcdReader r(path);  // a PCD file (anything else is a PcdError)
        c = cloud::read_cloud(r);
    }
    const auto& el = c.header.elements[0];
    auto& chunk = c.elements[0];
    py::dict fields;
    std::size_t padding = 0;
    for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const auto& p = el.properties[k];
        py::array a = values_array(std::move(chunk.columns[k].values));
        if (p.count > 1) a = a.attr("reshape")(py::make_tuple(py::ssize_t(el.count), py::ssize_t(p.count)));  // a view
        const std::string key = p.name == "_" ? "_" + std::to_string(padding++) : p.name;
        if (fields.contains(header_str(key)))  // a field named as read_pcd names padding ("_0"): neither dropped
            throw tframe::pcd::Error(path + ": the field '" + key + "' and a padding field '_' both come as '" + key +
                                     "' (read_pcd gives the n-th padding field as '_n'): rename the field");
        fields[header_str(key)] = a;
    }
    py::list comments;
    for (const auto& line : c.header.comments) comments.append(header_str(line));
    const auto& v = c.header.viewpoint;
    py::dict out;
    out["fields"] = fields;
    out["width"] = c.header.width;
    out["height"] = c.header.height;
    out["viewpoint"] = py::make_tuple(v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
    out["data"] = c.header.encoding;
    out["comments"] = comments;
    return out;
}

void write_pcd_py(py::handle path_obj, py::dict fields, py::object width, std::uint64_t height, py::object viewpoint,
                  const std::string& data, py::object comments) {
    const std::string where = "tframe.write_pcd";
    const std::string path = path_arg(path_obj, where + ": path");
    cloud::Header h;
    h.format = cloud::Format::pcd;
    h.encoding = data;
    tframe::pcd::data_of(h, where + ": data");  // (a PcdError naming the argument)
    if (comments.is_none()) {
        h.comments.push_back("# .PCD v0.7 - Point Cloud Data file format");
    } else {
        for (py::handle c : comments) {
            std::string line = header_bytes(c);
            if (line.empty() || line[0] != '#') line = "# " + line;
            h.comments.push_back(line);
        }
    }
    cloud::Element el{"vertex", 0, {}};
    cloud::Chunk chunk;
    std::optional<std::size_t> count;
    for (auto [name, value] : fields) {
        const std::string what = "field " + header_bytes(name);
        cloud::Property p;
        p.name = header_bytes(name);
        if (is_padding_name(p.name)) p.name = "_";
        if (!py::isinstance<py::array>(value)) throw py::type_error(where + ": " + what + " must be a numpy array");
        auto a = py::reinterpret_borrow<py::array>(value);
        if (a.ndim() != 1 && a.ndim() != 2)
            throw py::value_error(where + ": " + what + " must have shape (N,) or (N, COUNT), got shape " + shape_text(a));
        const std::size_t n = std::size_t(a.shape(0));
        if (a.ndim() == 2 && (a.shape(1) < 1 || a.shape(1) > 0xffffffffLL))
            throw py::value_error(where + ": " + what + " must have a COUNT from 1 to 2^32 - 1, got shape " + shape_text(a));
        p.count = a.ndim() == 2 ? std::uint32_t(a.shape(1)) : 1;
        try {
            p.type = ply_type(a.dtype(), what, true);
        } catch (const py::type_error&) {
            throw py::type_error(where + ": " + what + " has dtype " + std::string(py::str(a.dtype().attr("name"))) +
                                 ", which PCD has no type for");
        }
        // Row after row: record i's COUNT values one after the other (a copy only for a
        // non-contiguous array; to_values reads through the strides).
        const py::array flat = a.ndim() == 1 ? a : py::array(numpy().attr("ascontiguousarray")(a).attr("reshape")(-1));
        cloud::Column col;
        col.values = to_values(flat, p.type);
        if (count && *count != n)
            throw py::value_error(where + ": " + what + " has " + std::to_string(n) + " points, the fields before it " +
                                  std::to_string(*count));
        count = n;
        el.properties.push_back(p);
        chunk.columns.push_back(std::move(col));
    }
    el.count = count.value_or(0);
    chunk.size = std::size_t(el.count);
    h.elements.push_back(el);
    h.height = height;
    h.width = width.is_none() ? (height > 0 ? el.count / height : 0) : width.cast<std::uint64_t>();
    if (!viewpoint.is_none()) h.viewpoint = small<7>(viewpoint, where, "viewpoint");
    cloud::check_header(h, where);  // every rule, naming the argument, before the file exists
    py::gil_scoped_release release;
    cloud::write_cloud(path, {h, {std::move(chunk)}});
}

/// 'ply' or 'pcd': a cloud file's format, told by its content (cloud::open's rule: the
/// first line); anything else is the PLY reader's error, as for the commands.
std::string cloud_format_py(py::handle path_obj) {
    const std::string path = path_arg(path_obj, "tframe.read_cloud: path");
    py::gil_scoped_release release;
    return cloud::open(path)->header().format == cloud::Format::pcd ? "pcd" : "ply";
}

/// 'ply' or 'pcd': the format an output's extension names (cloud::format_of_path).
std::string format_of_name_py(py::handle path_obj) {
    const std::string path = path_arg(path_obj, "tframe.write_cloud: path");
    return cloud::format_of_path(path) == cloud::Format::pcd ? "pcd" : "ply";
}

}  // namespace

void bind_clouds(py::module_& m) {
    // The signatures are written out (Python types, not pybind11's handle/object).
    py::options options;
    options.disable_function_signatures();
    m.def("read_pcd", &read_pcd_py, py::arg("path"),
          "read_pcd(path: str | bytes | os.PathLike) -> dict\n\n"
          "Reads a PCD file (PCL's format; VERSION 0.7 or 0.6; DATA ascii, binary or binary_compressed) whole.\n\n"
          "Returns {'fields': {name: numpy.ndarray}, 'width': int, 'height': int, 'viewpoint': tuple, "
          "'data': str, 'comments': list[str]}:\n"
          "  fields: every field in its own dtype (I and U of SIZE 1, 2, 4, 8 as int8 ... uint64, F of SIZE 4, 8 as "
          "float32, float64), shape (N,), or (N, COUNT) for a "
          "field with COUNT > 1 (a descriptor); padding fields '_' as '_0', '_1', ... (kept byte for byte); the "
          "values are in the file's units and frame (x, y, z: the cloud's frame), untouched; NaN points stay NaN. "
          "The arrays own the values read (no copy).\n"
          "  width, height: an organized cloud's points are height rows of width (field.reshape(height, width)); "
          "height 1 for an unorganized cloud.\n"
          "  viewpoint: the sensor pose (tx, ty, tz, qw, qx, qy, qz): the sensor frame's origin (the cloud's "
          "units) and orientation (w first), in the cloud's frame.\n"
          "  data: 'ascii', 'binary' or 'binary_compressed'. comments: the '#' lines, verbatim.\n"
          "A file that is not a PCD file, a malformed one, or one that cannot be opened is a tframe.PcdError "
          "naming the file and where (as read_ply's PlyError).");
    m.def("write_pcd", &write_pcd_py, py::arg("path"), py::arg("fields"), py::kw_only(), py::arg("width") = py::none(),
          py::arg("height") = 1, py::arg("viewpoint") = py::none(), py::arg("data") = "binary",
          py::arg("comments") = py::none(),
          "write_pcd(path: str | bytes | os.PathLike, fields: dict[str, numpy.ndarray], *, width: int | None = None, "
          "height: int = 1, viewpoint: Sequence[float] | None = None, data: str = 'binary', "
          "comments: Sequence[str] | None = None) -> None\n\n"
          "Writes a PCD file (VERSION 0.7) of the fields in their own dtypes (int8 to uint64, float32, float64; "
          "either byte order), in the order given.\n"
          "  fields: {name: array (N,) or (N, COUNT)}, every field N points; names '_0', '_1', ... are written "
          "as padding fields '_'. Values are written as they are (units and frame as given).\n"
          "  width, height: the organized layout (width * height = N); width defaults to N / height.\n"
          "  viewpoint: the sensor pose (tx, ty, tz, qw, qx, qy, qz) in the cloud's frame (default identity).\n"
          "  data: 'ascii', 'binary' or 'binary_compressed' (LZF).\n"
          "  comments: '#' lines ('# ' is put before a line without it); default the line PCL writes.\n"
          "The file appears complete or not at all; a header PCD cannot hold (a bad name, WIDTH * HEIGHT not N) "
          "is a tframe.PcdError before the file is created.");
    m.def("_cloud_format", &cloud_format_py, py::arg("path"),
          "_cloud_format(path: str | bytes | os.PathLike) -> str\n\n'ply' or 'pcd': the file's format by its content.");
    m.def("_format_of_name", &format_of_name_py, py::arg("path"),
          "_format_of_name(path: str | bytes | os.PathLike) -> str\n\n'ply' or 'pcd': the format an output's "
          "extension names (a FormatError for another).");
}

}  // namespace tframe_py
