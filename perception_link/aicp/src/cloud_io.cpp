#include "legato/aicp/cloud_io.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace legato::aicp {
namespace {

/// The first three numbers of a row, commas taken as spaces.
bool parse_xyz(std::string line, pcl::PointXYZ& p) {
  for (char& c : line) {
    if (c == ',' || c == '\t' || c == ';') c = ' ';
  }
  std::istringstream s(line);
  double v[3];
  for (double& x : v) {
    std::string tok;
    if (!(s >> tok)) return false;
    char* end = nullptr;
    x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || !std::isfinite(x)) return false;
  }
  p = pcl::PointXYZ(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
  return true;
}

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

}  // namespace

Points::Ptr read_xyz_text(const std::string& path, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot be read";
    return nullptr;
  }
  Points::Ptr cloud(new Points);
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    if (blank(line) || line[0] == '#') continue;
    pcl::PointXYZ p;
    if (!parse_xyz(line, p)) {
      if (n == 1) continue;  // a header
      error = path + ":" + std::to_string(n) + ": not three finite numbers: " + line.substr(0, 60);
      return nullptr;
    }
    cloud->push_back(p);
  }
  if (cloud->empty()) {
    error = path + ": no points";
    return nullptr;
  }
  return cloud;
}

Points::Ptr read_vtk_polydata(const std::string& path, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot be read";
    return nullptr;
  }
  std::string line;
  int n = 0;
  long count = -1;
  while (std::getline(f, line)) {
    ++n;
    if (line.rfind("POINTS", 0) == 0) {
      std::istringstream s(line.substr(6));
      if (!(s >> count) || count <= 0) {
        error = path + ":" + std::to_string(n) + ": bad POINTS line";
        return nullptr;
      }
      break;
    }
    if (line.rfind("BINARY", 0) == 0) {
      error = path + ": binary VTK is not read (ASCII only)";
      return nullptr;
    }
  }
  if (count < 0) {
    error = path + ": no POINTS section (not a VTK POLYDATA file?)";
    return nullptr;
  }
  Points::Ptr cloud(new Points);
  cloud->reserve(static_cast<std::size_t>(count));
  // Coordinates may run over several per line: read numbers until `count` points.
  std::vector<double> xyz;
  xyz.reserve(3);
  while (static_cast<long>(cloud->size()) < count && std::getline(f, line)) {
    ++n;
    std::istringstream s(line);
    std::string tok;
    while (s >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(x)) {
        std::ostringstream message;
        message << path << ':' << n << ": not a number: " << tok;
        error = message.str();
        return nullptr;
      }
      xyz.push_back(x);
      if (xyz.size() == 3) {
        cloud->push_back(pcl::PointXYZ(static_cast<float>(xyz[0]), static_cast<float>(xyz[1]),
                                       static_cast<float>(xyz[2])));
        xyz.clear();
      }
    }
  }
  if (static_cast<long>(cloud->size()) != count) {
    error = path + ": " + std::to_string(cloud->size()) + " of " + std::to_string(count) +
            " points (truncated)";
    return nullptr;
  }
  return cloud;
}

}  // namespace legato::aicp
