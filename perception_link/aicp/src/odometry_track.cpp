#include "legato/aicp/odometry_track.hpp"

#include <algorithm>

namespace legato::aicp {

void OdometryTrack::push(std::int64_t t_ns, const Quat& q_w_b, const Vec3& p_w_b,
                         const Vec3& v_base) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!entries_.empty() && t_ns <= entries_.back().t_ns) return;
  const Quat q = q_w_b.normalized();
  Entry e{t_ns, q, p_w_b, q * v_base, p_w_b};
  if (!entries_.empty() && t_ns - entries_.back().t_ns <= kMaxGapNs) {
    const Entry& last = entries_.back();
    const double dt = static_cast<double>(t_ns - last.t_ns) * 1e-9;
    e.p_odometry = last.p_odometry + 0.5 * dt * (last.v_world + e.v_world);
  }
  entries_.push_back(e);
  while (entries_.size() > kCapacity) entries_.pop_front();
}

bool OdometryTrack::bracket(std::int64_t t_ns, std::size_t& a, std::size_t& b, double& f) const {
  if (entries_.empty() || t_ns < entries_.front().t_ns || t_ns > entries_.back().t_ns) return false;
  const auto it = std::lower_bound(entries_.begin(), entries_.end(), t_ns,
                                   [](const Entry& e, std::int64_t t) { return e.t_ns < t; });
  b = static_cast<std::size_t>(it - entries_.begin());
  if (entries_[b].t_ns == t_ns) {
    a = b;
    f = 0.0;
    return true;
  }
  a = b - 1;
  const std::int64_t span = entries_[b].t_ns - entries_[a].t_ns;
  if (span > kMaxGapNs) return false;
  f = static_cast<double>(t_ns - entries_[a].t_ns) / static_cast<double>(span);
  return true;
}

bool OdometryTrack::odometry_at(std::int64_t t_ns, Mat3& R_w_b, Vec3& p_odometry) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::size_t a = 0, b = 0;
  double f = 0.0;
  if (!bracket(t_ns, a, b, f)) return false;
  R_w_b = entries_[a].q.slerp(f, entries_[b].q).toRotationMatrix();
  p_odometry = (1.0 - f) * entries_[a].p_odometry + f * entries_[b].p_odometry;
  return true;
}

bool OdometryTrack::world_offset_at(std::int64_t t_ns, Vec3& offset) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::size_t a = 0, b = 0;
  double f = 0.0;
  if (!bracket(t_ns, a, b, f)) return false;
  const Vec3 p = (1.0 - f) * entries_[a].p + f * entries_[b].p;
  const Vec3 o = (1.0 - f) * entries_[a].p_odometry + f * entries_[b].p_odometry;
  offset = p - o;
  return true;
}

std::int64_t OdometryTrack::latest_ns() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return entries_.empty() ? 0 : entries_.back().t_ns;
}

void translate(Reading& reading, const Vec3& offset) {
  const Eigen::Vector3f o = offset.cast<float>();
  for (pcl::PointXYZ& q : reading.points->points) q.getVector3fMap() += o;
  reading.p_w_b += offset;
}

}  // namespace legato::aicp
