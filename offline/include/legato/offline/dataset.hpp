#pragma once
// A recorded robot log in legato's dataset format (docs/dataset.md), read as streams: the IMU,
// the joints, optional foot contacts, optional delayed corrections (VO windows, AICP poses) and
// an optional ground truth. Every stream is read row by row, so memory stays flat in the log's
// length. A bad row (malformed, NaN, time not increasing) is refused with "file:line", counted
// and skipped; a dataset that cannot be used at all (no dataset.yaml, a missing stream, a joint
// of the config with no column) throws DatasetError.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "legato/config/robot_config.hpp"
#include "legato/estimator/correction.hpp"
#include "legato/estimator/samples.hpp"
#include "legato/offline/csv_reader.hpp"

namespace legato::offline {

/// dataset.yaml: what the folder holds.
struct DatasetInfo {
  std::string dir;
  int format_version = 0;      // 1 (legato-sim record before contacts) or 2
  double imu_rate_hz = 0.0;    // as recorded; 0 when not given
  double joint_rate_hz = 0.0;  // 0 when not given
  std::string description;
  bool has_contacts = false;     // contacts.csv
  bool has_corrections = false;  // corrections.csv
  bool has_orientation = false;  // orientation.csv: the IMU's own attitude filter
  std::string truth_file;        // ground_truth.tum (or .csv) in the folder; empty if none
};

/// Reads DIR/dataset.yaml (format_version 1 or 2) and looks for the optional files.
DatasetInfo read_dataset_info(const std::string& dir);

/// Refused input, by reason, with the first messages kept for the summary.
struct RefusalLog {
  long malformed = 0;                       // wrong number of fields, not a number
  long non_finite = 0;                      // NaN or infinity
  long time_not_increasing = 0;             // a time equal to or before the previous row's
  long unknown_columns = 0;                 // a column naming nothing of the config (ignored)
  std::vector<std::string> first_messages;  // the first kMaxMessages
  long messages = 0;
  static constexpr std::size_t kMaxMessages = 20;
  /// Called with every message as it happens (e.g. to print it); may be empty.
  std::function<void(const std::string&)> on_message;

  void add(long& counter, const std::string& message);
  [[nodiscard]] long total_rows() const { return malformed + non_finite + time_not_increasing; }
};

/// Rows read and used of one stream.
struct StreamStats {
  long rows = 0;
  long used = 0;
};

/// What every stream of the dataset has: its file, where refusals go, its counts, the row being
/// read and the time of the last row taken (rows must come in time order).
class CsvStream {
 public:
  [[nodiscard]] const StreamStats& stats() const { return stats_; }
  [[nodiscard]] double fraction_read() const { return csv_.fraction_read(); }

 protected:
  CsvStream(const std::string& path, RefusalLog& log) : csv_(path), log_(log) {}
  /// The column `name`; throws DatasetError "file:1: no column 'name'" when there is none.
  [[nodiscard]] int required_column(const std::string& name) const;
  /// Takes the row at time t: counts it used and makes t the time the next row must pass.
  void take(TimeNs t) {
    last_ns_ = t;
    have_last_ = true;
    ++stats_.used;
  }

  CsvReader csv_;
  RefusalLog& log_;
  StreamStats stats_;
  std::vector<std::string_view> fields_;
  std::vector<double> values_;
  std::int64_t time_ = 0;
  TimeNs last_ns_ = 0;
  bool have_last_ = false;
};

/// imu.csv: time_ns, gyro_x, gyro_y, gyro_z (rad/s), accel_x, accel_y, accel_z (m/s^2).
class ImuStream : public CsvStream {
 public:
  ImuStream(const std::string& path, RefusalLog& log);
  /// The next good sample; false at the end.
  bool next(ImuSample& out);

 private:
  std::array<int, 7> col_{};
};

/// One row of joints.csv, in the config's legs and joints (raw drive convention).
struct JointRow {
  TimeNs time_ns = 0;
  std::array<LegJointSample, kMaxLegs> legs{};
};

/// joints.csv: time_ns, then per joint <name>_q (rad), <name>_qd (rad/s), <name>_tau (N m),
/// where <name> is the config's <LEG>_<JOINT>, the joint's own name when it is unique in the
/// config, or <LEG>_<index> (legato-sim record). _tau may be left out unless the contact comes
/// from joint torques.
class JointStream : public CsvStream {
 public:
  JointStream(const std::string& path, const config::RobotConfig& robot, RefusalLog& log);
  bool next(JointRow& out);

 private:
  struct Column {
    int q = -1, qd = -1, tau = -1;
  };
  int num_legs_ = 0;
  std::array<int, kMaxLegs> joints_per_leg_{};
  std::array<std::array<Column, kMaxJointsPerLeg>, kMaxLegs> col_{};
  int time_col_ = -1;
};

/// One row of contacts.csv: per leg the foot's normal force (N) and / or contact flag.
struct ContactRow {
  TimeNs time_ns = 0;
  std::array<double, kMaxLegs> normal_force{};
  std::array<bool, kMaxLegs> flag{};
};

/// contacts.csv: time_ns, then per leg <LEG>_fz (the normal force of a force sensor or a
/// wrench's z; <LEG>_fx, _fy, _tx, _ty, _tz may stand beside it) or <LEG>_contact (0 / 1).
class ContactStream : public CsvStream {
 public:
  ContactStream(const std::string& path, const config::RobotConfig& robot, RefusalLog& log);
  bool next(ContactRow& out);

 private:
  ContactForceSource source_;
  int num_legs_ = 0;
  std::array<int, kMaxLegs> col_{};
  int time_col_ = -1;
};

/// A delayed correction with the time it reaches the estimator.
struct TimedCorrection {
  TimeNs arrival_ns = 0;
  Correction correction;
};

/// corrections.csv: arrival_ns, source (vo | aicp), t_start_ns, t_end_ns, tx, ty, tz, qw, qx, qy,
/// qz, then the 21 entries of the covariance's upper triangle row by row (c00, c01, ... c55;
/// [translation, rotation vector]); rows in arrival order.
class CorrectionStream : public CsvStream {
 public:
  CorrectionStream(const std::string& path, RefusalLog& log);
  bool next(TimedCorrection& out);

 private:
  std::vector<int> col_;
  std::uint32_t next_sequence_[2] = {1, 1};
};

/// How the joint (and contact) rows are held at each IMU sample.
struct AssemblyOptions {
  /// A joint row older than this at an IMU sample makes the legs stale (0: 2.5 joint periods,
  /// from dataset.yaml's joint_rate_hz, else from the first rows).
  double max_joint_age_s = 0.0;
};

/// The newest row of a stream at or before a time (the firmware's hold of a drive's last
/// reading), with the next row waiting until its time comes.
template <typename Row>
struct HeldRow {
  Row current{}, ahead{};
  bool have_current = false, have_ahead = false, done = false;

  template <typename Stream>
  void advance_to(Stream& stream, TimeNs t) {
    while (!done) {
      if (!have_ahead) {
        have_ahead = stream.next(ahead);
        if (!have_ahead) {
          done = true;
          break;
        }
      }
      if (ahead.time_ns > t) break;
      current = ahead;
      have_current = true;
      have_ahead = false;
    }
  }
  /// Whether the held row is at most max_age_ns older than t.
  [[nodiscard]] bool fresh(TimeNs t, TimeNs max_age_ns) const {
    return have_current && t - current.time_ns <= max_age_ns;
  }
};

/// The tick's inputs as the firmware assembles them: every IMU sample, with the newest joint row
/// (and contact row) at or before it. Legs are valid while that row is fresh.
class SampleAssembly {
 public:
  SampleAssembly(const config::RobotConfig& robot, const DatasetInfo& info,
                 const AssemblyOptions& options, RefusalLog& log);
  /// The next IMU sample and its joint sample; false at the end of the IMU stream.
  bool next(ImuSample& imu, JointSample& joints);

  [[nodiscard]] const StreamStats& imu_stats() const { return imu_.stats(); }
  [[nodiscard]] const StreamStats& joint_stats() const { return joints_.stats(); }
  [[nodiscard]] const StreamStats* contact_stats() const {
    return contacts_ ? &contacts_->stats() : nullptr;
  }
  [[nodiscard]] double max_joint_age_s() const { return 1e-9 * static_cast<double>(max_age_ns_); }
  /// IMU samples at which no joint row was fresh (every leg stale).
  [[nodiscard]] long samples_without_joints() const { return without_joints_; }
  [[nodiscard]] double fraction_read() const { return imu_.fraction_read(); }

 private:
  ContactForceSource source_;
  int num_legs_;
  ImuStream imu_;
  JointStream joints_;
  std::unique_ptr<ContactStream> contacts_;
  HeldRow<JointRow> joint_row_;
  HeldRow<ContactRow> contact_row_;
  TimeNs max_age_ns_ = 0;
  long without_joints_ = 0;
};

}  // namespace legato::offline
