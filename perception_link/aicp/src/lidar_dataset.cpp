#include "legato/aicp/lidar_dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <sstream>
#include <thread>
#include <vector>

namespace legato::aicp {
namespace {

// A beam count beyond any line scanner's: a row that claims more ends the reading (its ranges
// cannot be told from the next line's).
constexpr long kMaxBeams = 100000;

struct Row {
  std::int64_t start_ns = 0;
  std::int64_t beam_period_ns = 0;
  double angle_start = 0.0;
  double rate = 0.0;
  long beams = 0;
};

/// A scans.csv row; false when it does not have six numeric fields.
bool parse_row(const std::string& line, Row& r) {
  std::vector<std::string> col;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) col.push_back(x);
  if (col.size() != 6) return false;
  try {
    std::size_t used = 0;
    auto whole = [&used](const std::string& v) {
      const long long x = std::stoll(v, &used);
      if (used != v.size()) throw std::invalid_argument(v);
      return x;
    };
    auto real = [&used](const std::string& v) {
      const double x = std::stod(v, &used);
      if (used != v.size()) throw std::invalid_argument(v);
      return x;
    };
    whole(col[0]);  // the index: checked, not used
    r.start_ns = whole(col[1]);
    r.beam_period_ns = whole(col[2]);
    r.angle_start = real(col[3]);
    r.rate = real(col[4]);
    r.beams = static_cast<long>(whole(col[5]));
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

float le_float(const char* b) {
  const std::uint32_t bits = static_cast<std::uint32_t>(static_cast<unsigned char>(b[0])) |
                             static_cast<std::uint32_t>(static_cast<unsigned char>(b[1])) << 8 |
                             static_cast<std::uint32_t>(static_cast<unsigned char>(b[2])) << 16 |
                             static_cast<std::uint32_t>(static_cast<unsigned char>(b[3])) << 24;
  float x = 0.0F;
  static_assert(sizeof(bits) == sizeof(x));
  std::memcpy(&x, &bits, sizeof(x));
  return x;
}

}  // namespace

std::unique_ptr<LidarDatasetReader> LidarDatasetReader::open(const std::string& dir,
                                                             std::string& error) {
  std::unique_ptr<LidarDatasetReader> r(new LidarDatasetReader);
  const std::string yaml_path = dir + "/dataset.yaml";
  try {
    const YAML::Node root = YAML::LoadFile(yaml_path);
    const YAML::Node l = root["lidar"];
    if (!l || !l.IsMap()) {
      error = yaml_path + " has no lidar section (recorded with --no-lidar?)";
      return nullptr;
    }
    LidarDatasetInfo& i = r->info_;
    i.geometry.beams = l["beams"].as<int>();
    i.geometry.fov_rad = l["fov_rad"].as<double>();
    const YAML::Node t = l["t_base_spindle"];
    if (!t || !t.IsSequence() || t.size() != 3) {
      error = yaml_path + ": lidar.t_base_spindle must be a list of 3 numbers";
      return nullptr;
    }
    i.geometry.t_base_spindle = Vec3(t[0].as<double>(), t[1].as<double>(), t[2].as<double>());
    i.scan_rate_hz = l["scan_rate_hz"].as<double>();
    i.min_range_m = l["min_range_m"].as<double>();
    i.max_range_m = l["max_range_m"].as<double>();
    i.spindle_rpm = l["spindle_rpm"].as<double>();
    i.live = root["live"] && root["live"].as<bool>();
  } catch (const YAML::Exception& e) {
    error = yaml_path + ": " + e.what();
    return nullptr;
  }
  const LidarDatasetInfo& i = r->info_;
  if (i.geometry.beams < 2 || i.geometry.beams > kMaxBeams ||
      !(i.geometry.fov_rad > 0.0 && i.geometry.fov_rad < 2.0 * std::numbers::pi) ||
      !(i.scan_rate_hz > 0.0) || !(i.min_range_m >= 0.0 && i.max_range_m > i.min_range_m) ||
      !i.geometry.t_base_spindle.allFinite()) {
    error = yaml_path +
            ": lidar section out of range (beams 2-100000, fov in (0, 2 pi), scan rate > 0, "
            "0 <= min_range_m < max_range_m)";
    return nullptr;
  }
  r->scans_path_ = dir + "/lidar/scans.csv";
  {
    std::ifstream count(r->scans_path_);
    if (!count) {
      error = "cannot read " + r->scans_path_;
      return nullptr;
    }
    std::string line;
    std::getline(count, line);  // header
    while (!r->info_.live && std::getline(count, line))
      if (!line.empty() && line != "end") ++r->info_.lines;
  }
  r->scans_.open(r->scans_path_);
  std::string header;
  std::getline(r->scans_, header);
  if (header.rfind("index,start_ns", 0) != 0) {
    error = r->scans_path_ + ": the first line is not the header (index,start_ns,...)";
    return nullptr;
  }
  const std::string ranges_path = dir + "/lidar/ranges.f32";
  r->ranges_.open(ranges_path, std::ios::binary);
  if (!r->ranges_) {
    error = "cannot read " + ranges_path;
    return nullptr;
  }
  return r;
}

bool LidarDatasetReader::read_row(std::string& line) {
  if (!info_.live) return static_cast<bool>(std::getline(scans_, line));
  scans_.clear();
  const std::streampos at = scans_.tellg();
  if (std::getline(scans_, line) && !scans_.eof()) return true;
  scans_.clear();
  scans_.seekg(at);  // a partial row, or none yet
  return false;
}

LidarRead LidarDatasetReader::next(LineScan& out, std::string& error) {
  using Clock = std::chrono::steady_clock;
  const auto give_up = Clock::now() + std::chrono::duration<double>(idle_timeout_s_);
  std::string line;
  while (!end_seen_) {
    if (!read_row(line)) {
      if (!info_.live) return LidarRead::kEnd;
      if (stop_ != nullptr && stop_->load()) return LidarRead::kEnd;
      if (Clock::now() > give_up) {
        char waited[32];
        std::snprintf(waited, sizeof waited, "%.1f", idle_timeout_s_);
        error = scans_path_ + ": no new line for " + waited +
                " s: the stream stopped without its end row";
        return LidarRead::kEnd;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (line == "end") {
      end_seen_ = true;
      break;
    }
    ++row_;
    if (line.empty()) continue;
    const std::string where = scans_path_ + " row " + std::to_string(row_);
    Row r;
    if (!parse_row(line, r)) {
      // Its beam count is unknown, so the ranges of the lines after it cannot be found.
      error = where + ": malformed (" + line.substr(0, 60) + "); the lines after it are not read";
      return LidarRead::kEnd;
    }
    if (r.beams < 0 || r.beams > kMaxBeams) {
      error = where + ": " + std::to_string(r.beams) + " beams; the lines after it are not read";
      return LidarRead::kEnd;
    }
    bytes_.resize(static_cast<std::size_t>(r.beams) * 4);
    ranges_.clear();  // a live stream's ranges may have been at their end before this line
    ranges_.read(bytes_.data(), static_cast<std::streamsize>(bytes_.size()));
    if (ranges_.gcount() != static_cast<std::streamsize>(bytes_.size())) {
      error = where + ": ranges.f32 ends inside this line (" + std::to_string(ranges_.gcount()) +
              " of " + std::to_string(bytes_.size()) + " bytes)";
      return LidarRead::kEnd;
    }
    out.start_ns = r.start_ns;
    out.beam_period_ns = r.beam_period_ns;
    out.spindle_angle_start = r.angle_start;
    out.spindle_rate = r.rate;
    out.ranges.resize(static_cast<std::size_t>(r.beams));
    for (std::size_t k = 0; k < out.ranges.size(); ++k) out.ranges[k] = le_float(&bytes_[4 * k]);
    ++read_;
    return LidarRead::kLine;
  }
  return LidarRead::kEnd;
}

}  // namespace legato::aicp
