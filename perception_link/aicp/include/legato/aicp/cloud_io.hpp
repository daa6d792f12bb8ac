#pragma once
// Reading point clouds from files: text x y z (comma- or whitespace-separated, an optional
// header, extra columns ignored) and legacy ASCII VTK POLYDATA. For tests, prior maps and tools.
#include <string>

#include "legato/aicp/point_cloud.hpp"

namespace legato::aicp {

/// Null with `error` set ("<path>:<line>: ...") when the file cannot be read or holds no point.
/// Rows that are not three finite numbers are refused with their line number.
Points::Ptr read_xyz_text(const std::string& path, std::string& error);
Points::Ptr read_vtk_polydata(const std::string& path, std::string& error);

}  // namespace legato::aicp
