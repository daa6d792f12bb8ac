#include "legato/eval/ddt.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace legato::eval {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
}

double yaw_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

namespace {

Vec3 body_relative_translation(const PosePoint& a, const PosePoint& b) {
  return a.orientation.conjugate() * (b.position - a.position);
}

}  // namespace

DdtResult drift_per_distance_traveled(const std::vector<PosePoint>& est,
                                      const std::vector<PosePoint>& truth, const DdtOptions& o) {
  if (est.size() != truth.size()) {
    throw std::invalid_argument("drift_per_distance_traveled: trajectories differ in length");
  }
  DdtResult r;
  if (truth.size() < 2) return r;
  // Path integral of the true motion: prefix sums.
  std::vector<double> path(truth.size(), 0.0);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    path[i] = path[i - 1] + (truth[i].position - truth[i - 1].position).norm();
  }
  const auto window_ns = static_cast<TimeNs>(o.window_s * 1e9);
  const auto stride_ns = static_cast<TimeNs>(o.stride_s * 1e9);
  std::vector<double> xyz, xy, x, y, z, yaw;
  std::size_t start = 0;
  TimeNs next_end = truth.front().time_ns + window_ns;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    if (truth[k].time_ns < next_end) continue;
    next_end = truth[k].time_ns + stride_ns;
    while (start + 1 < k && truth[start + 1].time_ns <= truth[k].time_ns - window_ns) ++start;
    const double length = path[k] - path[start];
    if (length < o.min_path_m) continue;
    const Vec3 d = body_relative_translation(truth[start], truth[k]) -
                   body_relative_translation(est[start], est[k]);
    xyz.push_back(100.0 * d.norm() / length);
    r.window_end_s.push_back(static_cast<double>(truth[k].time_ns - truth.front().time_ns) *
                             kNsToS);
    xy.push_back(100.0 * d.head<2>().norm() / length);
    x.push_back(100.0 * std::abs(d.x()) / length);
    y.push_back(100.0 * std::abs(d.y()) / length);
    z.push_back(100.0 * std::abs(d.z()) / length);
    const double dyaw_est =
        std::remainder(yaw_of(est[k].orientation) - yaw_of(est[start].orientation), 2 * M_PI);
    const double dyaw_true =
        std::remainder(yaw_of(truth[k].orientation) - yaw_of(truth[start].orientation), 2 * M_PI);
    const double seconds = static_cast<double>(truth[k].time_ns - truth[start].time_ns) * kNsToS;
    yaw.push_back(std::abs(std::remainder(dyaw_est - dyaw_true, 2 * M_PI)) * 180.0 / M_PI /
                  seconds);
  }
  r.windows = static_cast<int>(xyz.size());
  r.window_xyz = xyz;
  r.xyz = median(xyz);
  r.xy = median(xy);
  r.x = median(x);
  r.y = median(y);
  r.z = median(z);
  r.yaw_drift_deg_per_s = median(yaw);
  return r;
}

TumWriter::TumWriter(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "w")) {
  if (f_ == nullptr) throw std::runtime_error("write_tum: cannot open " + path);
  std::fprintf(f_, "# timestamp tx ty tz qx qy qz qw\n");
}

TumWriter::~TumWriter() {
  if (f_ != nullptr) std::fclose(f_);
}

void TumWriter::write(TimeNs time_ns, const Vec3& position, const Quat& orientation) {
  const Quat q = orientation.normalized();
  // The time exactly (seconds and nine decimals, from the integer nanoseconds) and every value as
  // the shortest text that reads back to the same double (std::to_chars): two runs that should
  // agree can be compared bit for bit from their files, and a 1 kHz log's row per tick costs a
  // fraction of printf's.
  char line[256];
  char* p = line;
  char* const end = line + sizeof line;
  const TimeNs sec = time_ns / 1'000'000'000, ns = time_ns % 1'000'000'000;
  p += std::snprintf(p, 40, "%s%lld.%09lld", time_ns < 0 ? "-" : "",
                     static_cast<long long>(sec < 0 ? -sec : sec),
                     static_cast<long long>(ns < 0 ? -ns : ns));
  for (const double v : {position.x(), position.y(), position.z(), q.x(), q.y(), q.z(), q.w()}) {
    *p++ = ' ';
    p = std::to_chars(p, end - 1, v).ptr;  // at most 24 characters each: always fits
  }
  *p++ = '\n';
  std::fwrite(line, 1, static_cast<std::size_t>(p - line), f_);
}

void TumWriter::close() {
  const bool failed = std::ferror(f_) != 0;
  const bool close_failed = std::fclose(f_) != 0;
  f_ = nullptr;
  if (failed || close_failed) throw std::runtime_error("write_tum: cannot write " + path_);
}

void write_tum(const std::vector<PosePoint>& trajectory, const std::string& path) {
  TumWriter w(path);
  for (const PosePoint& p : trajectory) w.write(p.time_ns, p.position, p.orientation);
  w.close();
}

}  // namespace legato::eval
