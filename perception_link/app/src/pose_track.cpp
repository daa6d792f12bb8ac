#include "legato/perception/pose_track.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace legato::perception {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> col;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) col.push_back(x);
  return col;
}

}  // namespace

bool PoseTrack::load(const std::string& path, std::string& error) {
  t_.clear();
  p_.clear();
  q_.clear();
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return false;
  }
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  constexpr std::array<const char*, 8> kNames = {"time_ns", "x", "y", "z", "qw", "qx", "qy", "qz"};
  std::array<std::size_t, 8> idx{};
  for (std::size_t k = 0; k < kNames.size(); ++k) {
    const auto it = std::find(header.begin(), header.end(), kNames[k]);
    if (it == header.end()) {
      error = path + ": no column " + kNames[k] +
              " in the header (needs time_ns, x, y, z, qw, qx, qy, qz)";
      return false;
    }
    idx[k] = static_cast<std::size_t>(it - header.begin());
  }
  const std::size_t needed = *std::max_element(idx.begin(), idx.end()) + 1;
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> col = split(line);
    const std::string where = path + " row " + std::to_string(row);
    if (col.size() < needed) {
      error = where + ": " + std::to_string(col.size()) + " columns, the header has " +
              std::to_string(header.size());
      return false;
    }
    std::array<double, 7> v{};
    std::int64_t t = 0;
    try {
      std::size_t used = 0;
      t = std::stoll(col[idx[0]], &used);
      if (used != col[idx[0]].size()) throw std::invalid_argument(col[idx[0]]);
      for (std::size_t k = 1; k < 8; ++k) {
        v[k - 1] = std::stod(col[idx[k]], &used);
        if (used != col[idx[k]].size()) throw std::invalid_argument(col[idx[k]]);
      }
    } catch (const std::exception&) {
      error = where + ": not a number";
      return false;
    }
    if (!std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) {
      error = where + ": not finite";
      return false;
    }
    if (!t_.empty() && t <= t_.back()) {
      error = where + ": its time is not after the previous row's";
      return false;
    }
    const Quat q(v[3], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      error = where + ": the quaternion is not a unit one";
      return false;
    }
    t_.push_back(t);
    p_.emplace_back(v[0], v[1], v[2]);
    q_.push_back(q.normalized());
  }
  if (t_.size() < 2) {
    error = path + ": fewer than two poses";
    return false;
  }
  return true;
}

bool PoseTrack::pose_at(std::int64_t t_ns, Mat3& R_w_b, Vec3& p_w_b) const {
  if (t_.empty() || t_ns < t_.front() || t_ns > t_.back()) return false;
  const auto it = std::lower_bound(t_.begin(), t_.end(), t_ns);
  const auto j = static_cast<std::size_t>(it - t_.begin());
  if (t_[j] == t_ns) {
    R_w_b = q_[j].toRotationMatrix();
    p_w_b = p_[j];
    return true;
  }
  const std::size_t i = j - 1;
  if (t_[j] - t_[i] > kMaxGapNs) return false;
  const double f = static_cast<double>(t_ns - t_[i]) / static_cast<double>(t_[j] - t_[i]);
  R_w_b = q_[i].slerp(f, q_[j]).toRotationMatrix();
  p_w_b = p_[i] + f * (p_[j] - p_[i]);
  return true;
}

}  // namespace legato::perception
