#include "legato/offline/naive_odometry.hpp"

#include <cmath>

#include "legato/estimator/kinematics.hpp"

namespace legato::offline {

OrientationStream::OrientationStream(const std::string& path, RefusalLog& log)
    : CsvStream(path, log) {
  const char* names[5] = {"time_ns", "qw", "qx", "qy", "qz"};
  for (int i = 0; i < 5; ++i) col_[static_cast<std::size_t>(i)] = required_column(names[i]);
}

bool OrientationStream::next(TimeNs& time_ns, Quat& imu_attitude) {
  bool ok = false;
  while (csv_.next_numbers(col_[0], time_, values_, ok)) {
    ++stats_.rows;
    if (!ok) {
      log_.add(log_.malformed, csv_.where() + ": not a row of numbers; row refused");
      continue;
    }
    const Quat q(
        values_[static_cast<std::size_t>(col_[1])], values_[static_cast<std::size_t>(col_[2])],
        values_[static_cast<std::size_t>(col_[3])], values_[static_cast<std::size_t>(col_[4])]);
    if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-3) {
      log_.add(log_.non_finite, csv_.where() + ": a NaN or non-unit attitude; row refused");
      continue;
    }
    if (have_last_ && time_ <= last_ns_) {
      log_.add(log_.time_not_increasing, csv_.where() +
                                             ": time not after the previous row's; "
                                             "row refused");
      continue;
    }
    time_ns = time_;
    imu_attitude = q.normalized();
    take(time_);
    return true;
  }
  return false;
}

namespace {

config::RobotConfig with_foot_sensor(const config::RobotConfig& robot) {
  config::RobotConfig r = robot;
  r.estimator.contact.force_source = ContactForceSource::kFootSensor;
  return r;
}

}  // namespace

NaiveOdometry::NaiveOdometry(const config::RobotConfig& robot, const DatasetInfo& info,
                             RefusalLog& log)
    : robot_(robot),
      orientation_(info.dir + "/orientation.csv", log),
      contacts_(info.dir + "/contacts.csv", with_foot_sensor(robot), log) {}

bool NaiveOdometry::update(const JointSample& joints, TimeNs time_ns, eval::PosePoint& out) {
  attitude_.advance_to(orientation_reader_, time_ns);
  contact_.advance_to(contacts_, time_ns);
  if (!attitude_.have_current || !contact_.have_current) return false;
  const RobotModel& model = robot_.robot;
  // The stance foot: the one pressing hardest, among the legs with a fresh reading.
  int stance = -1;
  double most = 0.0;
  for (int l = 0; l < model.num_legs; ++l) {
    const double f = contact_.current.normal_force[static_cast<std::size_t>(l)];
    if (joints.legs[static_cast<std::size_t>(l)].valid && f > most) {
      most = f;
      stance = l;
    }
  }
  if (stance < 0) return false;
  const Mat3 R_wb = attitude_.current.q.toRotationMatrix() * model.R_base_imu.transpose();
  const auto foot_in_base = [&](int l) {
    const LegModel& leg = model.legs[static_cast<std::size_t>(l)];
    const LegJointSample& js = joints.legs[static_cast<std::size_t>(l)];
    LegJointVec q = LegJointVec::Zero();
    for (int j = 0; j < leg.num_joints; ++j) {
      const JointModel& jm = leg.joints[static_cast<std::size_t>(j)];
      q[j] = jm.sign * js.position[j] + jm.offset;
    }
    LegKinematics k;
    leg_forward_kinematics(leg, q, k);
    return Vec3(k.foot_position - Vec3(0.0, 0.0, leg.foot_radius));
  };
  if (stance_ < 0) {
    anchor_ = R_wb * foot_in_base(stance);  // the base starts at the origin
  } else if (stance != stance_) {
    // The new stance foot is anchored where the kinematics put it now.
    const Vec3 base = anchor_ - R_wb * foot_in_base(stance_);
    anchor_ = base + R_wb * foot_in_base(stance);
  }
  stance_ = stance;
  out.time_ns = time_ns;
  out.orientation = Quat(R_wb).normalized();
  out.position = anchor_ - R_wb * foot_in_base(stance);
  return true;
}

}  // namespace legato::offline
