// dataset.yaml and the optional files beside it (docs/dataset.md).
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "legato/offline/dataset.hpp"

namespace legato::offline {
namespace {

double optional_rate(const YAML::Node& root, const char* key, const std::string& file) {
  const YAML::Node n = root[key];
  if (!n) return 0.0;
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw DatasetError(file + ":" + std::to_string(n.Mark().line + 1) + ": " + key +
                       ": not a number");
  }
  if (!(v > 0.0 && v <= 1e6))
    throw DatasetError(file + ":" + std::to_string(n.Mark().line + 1) + ": " + key +
                       ": must be a rate in (0, 1e6] Hz");
  return v;
}

}  // namespace

DatasetInfo read_dataset_info(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw DatasetError(dir + ": not a directory");
  const std::string file = dir + "/dataset.yaml";
  if (!fs::is_regular_file(file, ec))
    throw DatasetError(dir +
                       ": not a legato dataset (no dataset.yaml; docs/dataset.md, or import "
                       "a log with legato-import)");
  if (fs::file_size(file, ec) > (1u << 20)) throw DatasetError(file + ": larger than 1 MB");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw DatasetError(file + ":" + std::to_string(e.mark.line + 1) + ": YAML: " + e.msg);
  }
  if (!root.IsMap()) throw DatasetError(file + ": expected a map of keys");
  DatasetInfo info;
  info.dir = dir;
  const YAML::Node v = root["format_version"];
  if (!v) throw DatasetError(file + ": format_version: missing (1 or 2)");
  try {
    info.format_version = v.as<int>();
  } catch (const YAML::Exception&) {
    info.format_version = -1;
  }
  if (info.format_version != 1 && info.format_version != 2)
    throw DatasetError(file + ":" + std::to_string(v.Mark().line + 1) +
                       ": format_version: must be 1 or 2 (this legato reads those), got '" +
                       v.Scalar() + "'");
  info.imu_rate_hz = optional_rate(root, "imu_rate_hz", file);
  info.joint_rate_hz = optional_rate(root, "joint_rate_hz", file);
  if (const YAML::Node d = root["description"]; d && d.IsScalar()) info.description = d.Scalar();
  info.has_contacts = fs::is_regular_file(dir + "/contacts.csv", ec);
  info.has_corrections = fs::is_regular_file(dir + "/corrections.csv", ec);
  info.has_orientation = fs::is_regular_file(dir + "/orientation.csv", ec);
  for (const char* name : {"ground_truth.tum", "ground_truth.csv"}) {
    if (fs::is_regular_file(dir + "/" + name, ec)) {
      info.truth_file = dir + "/" + name;
      break;
    }
  }
  return info;
}

}  // namespace legato::offline
