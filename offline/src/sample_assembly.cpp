// The tick's inputs from a dataset, as the firmware's sample assembly makes them on the robot
// (drivers/): each IMU sample with the newest joint reading at or before it, legs stale when
// that reading is too old.
#include <algorithm>
#include <vector>

#include "legato/offline/dataset.hpp"

namespace legato::offline {
namespace {

/// 2.5 median periods of the first rows of joints.csv (0 when it has fewer than two rows).
TimeNs age_from_first_rows(const std::string& path) {
  CsvReader csv(path);
  const int t = csv.column("time_ns");
  std::vector<std::string_view> fields;
  std::vector<TimeNs> times;
  while (times.size() < 51 && csv.next(fields)) {
    TimeNs v = 0;
    if (t >= 0 && static_cast<std::size_t>(t) < fields.size() &&
        parse_int64(fields[static_cast<std::size_t>(t)], v) && (times.empty() || v > times.back()))
      times.push_back(v);
  }
  if (times.size() < 2) return 0;
  std::vector<TimeNs> dt;
  for (std::size_t i = 1; i < times.size(); ++i) dt.push_back(times[i] - times[i - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2] * 5 / 2;
}

}  // namespace

SampleAssembly::SampleAssembly(const config::RobotConfig& robot, const DatasetInfo& info,
                               const AssemblyOptions& options, RefusalLog& log)
    : source_(robot.estimator.contact.force_source),
      num_legs_(robot.robot.num_legs),
      imu_(info.dir + "/imu.csv", log),
      joints_(info.dir + "/joints.csv", robot, log) {
  if (source_ != ContactForceSource::kJointTorques) {
    if (!info.has_contacts)
      throw DatasetError(
          info.dir + ": no contacts.csv, and estimator.contact.force_source is " +
          (source_ == ContactForceSource::kFootSensor ? "foot_sensor" : "contact_flag") +
          " (docs/dataset.md)");
    contacts_ = std::make_unique<ContactStream>(info.dir + "/contacts.csv", robot, log);
  }
  if (options.max_joint_age_s > 0.0) {
    max_age_ns_ = static_cast<TimeNs>(options.max_joint_age_s * 1e9);
  } else if (info.joint_rate_hz > 0.0) {
    max_age_ns_ = static_cast<TimeNs>(2.5e9 / info.joint_rate_hz);
  } else {
    max_age_ns_ = age_from_first_rows(info.dir + "/joints.csv");
  }
  if (max_age_ns_ <= 0) max_age_ns_ = 5'000'000;  // a file of one row: 5 ms
}

bool SampleAssembly::next(ImuSample& imu, JointSample& joints) {
  if (!imu_.next(imu)) return false;
  // The newest joint (and contact) row at or before the IMU sample; rows ahead of it wait.
  joint_row_.advance_to(joints_, imu.time_ns);
  if (contacts_) contact_row_.advance_to(*contacts_, imu.time_ns);
  const bool fresh = joint_row_.fresh(imu.time_ns, max_age_ns_);
  const bool contact_fresh = !contacts_ || contact_row_.fresh(imu.time_ns, max_age_ns_);
  const JointRow& current = joint_row_.current;
  joints.time_ns = joint_row_.have_current ? current.time_ns : imu.time_ns;
  for (int l = 0; l < kMaxLegs; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    joints.legs[lu] = current.legs[lu];
    joints.legs[lu].valid = l < num_legs_ && fresh && contact_fresh;
    if (contacts_) {
      joints.legs[lu].foot_normal_force = contact_row_.current.normal_force[lu];
      joints.legs[lu].foot_contact_flag = contact_row_.current.flag[lu];
    }
  }
  if (!fresh) ++without_joints_;
  return true;
}

}  // namespace legato::offline
