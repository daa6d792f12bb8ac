#pragma once
// The reference baseline that legato-estimate prints beside the estimator: a naive
// foot-anchored odometry with no filter at all. The base's orientation is the IMU's own attitude
// filter's (orientation.csv, e.g. an Xsens's on-board estimate) through the configured mounting;
// the stance foot is the one pressing hardest (contacts.csv); its contact point is held fixed in
// the world while it is the stance foot, and the base is placed from it through the legs'
// kinematics. When the stance foot changes, the new one is anchored where the kinematics put it.
// Whatever it gets right or wrong comes from the kinematics and the attitude filter alone: an
// estimator that fuses the IMU with leg odometry should beat it.
#include <array>
#include <memory>
#include <string>

#include "legato/config/robot_config.hpp"
#include "legato/estimator/samples.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/offline/dataset.hpp"

namespace legato::offline {

/// orientation.csv: time_ns, qw, qx, qy, qz: the IMU frame's attitude from its own filter (its
/// world's yaw is arbitrary).
class OrientationStream : public CsvStream {
 public:
  OrientationStream(const std::string& path, RefusalLog& log);
  /// The next good row; false at the end.
  bool next(TimeNs& time_ns, Quat& imu_attitude);

 private:
  std::array<int, 5> col_{};
};

class NaiveOdometry {
 public:
  /// Needs the dataset's orientation.csv and a contacts.csv with each leg's normal force.
  NaiveOdometry(const config::RobotConfig& robot, const DatasetInfo& info, RefusalLog& log);
  // It reads through a pointer to its own stream and keeps the config by reference.
  NaiveOdometry(const NaiveOdometry&) = delete;
  NaiveOdometry& operator=(const NaiveOdometry&) = delete;
  /// The baseline's base pose at the tick of `joints` (after SampleAssembly); false until it has
  /// an attitude and a stance foot.
  bool update(const JointSample& joints, TimeNs time_ns, eval::PosePoint& out);

 private:
  const config::RobotConfig& robot_;
  OrientationStream orientation_;
  ContactStream contacts_;
  struct OrientationRow {
    TimeNs time_ns = 0;
    Quat q = Quat::Identity();
  };
  struct OrientationReader {
    OrientationStream* stream;
    bool next(OrientationRow& r) { return stream->next(r.time_ns, r.q); }
  };
  OrientationReader orientation_reader_{&orientation_};
  HeldRow<OrientationRow> attitude_;
  HeldRow<ContactRow> contact_;
  int stance_ = -1;
  Vec3 anchor_ = Vec3::Zero();  // the stance foot's contact point in the world
};

}  // namespace legato::offline
