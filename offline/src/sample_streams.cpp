// The dataset's CSV streams, row by row (docs/dataset.md).
#include <cmath>
#include <string>

#include "legato/offline/dataset.hpp"

namespace legato::offline {
namespace {

std::string leg_name(const config::RobotConfig& r, int l) {
  return std::string(r.robot.legs[static_cast<std::size_t>(l)].name_view());
}

/// Checks a row's time: parsed, after the previous one. Counts and reports otherwise.
bool row_time(const CsvReader& csv, std::string_view field, RefusalLog& log, TimeNs& last,
              bool& have_last, TimeNs& out, bool equal_allowed = false) {
  if (!parse_int64(field, out)) {
    log.add(log.malformed, csv.where() + ": time '" + std::string(field) +
                               "' is not a whole number of nanoseconds; row refused");
    return false;
  }
  if (have_last && (out < last || (out == last && !equal_allowed))) {
    log.add(log.time_not_increasing, csv.where() + ": time " + std::to_string(out) +
                                         " ns is not after the previous row's (" +
                                         std::to_string(last) + " ns); row refused");
    return false;
  }
  return true;
}

/// A parsed row's time: after the previous one. Counts and reports otherwise.
bool time_in_order(const CsvReader& csv, TimeNs t, RefusalLog& log, TimeNs last, bool have_last) {
  if (!have_last || t > last) return true;
  log.add(log.time_not_increasing, csv.where() + ": time " + std::to_string(t) +
                                       " ns is not after the previous row's (" +
                                       std::to_string(last) + " ns); row refused");
  return false;
}

/// Parses field `col` of the row, reporting a malformed or non-finite value.
bool row_number(const CsvReader& csv, const std::vector<std::string_view>& fields, int col,
                RefusalLog& log, bool& non_finite, double& out) {
  if (!parse_double(fields[static_cast<std::size_t>(col)], out)) {
    log.add(log.malformed, csv.where() + ": column " + csv.header()[static_cast<std::size_t>(col)] +
                               ": '" + std::string(fields[static_cast<std::size_t>(col)]) +
                               "' is not a number; row refused");
    return false;
  }
  if (!std::isfinite(out)) non_finite = true;
  return true;
}

bool row_width(const CsvReader& csv, const std::vector<std::string_view>& fields, RefusalLog& log) {
  if (fields.size() == csv.header().size()) return true;
  log.add(log.malformed, csv.where() + ": " + std::to_string(fields.size()) +
                             " fields, the header has " + std::to_string(csv.header().size()) +
                             "; row refused");
  return false;
}

constexpr const char* kNoVelocity = "has a position column but no velocity column (_qd)";
constexpr const char* kNoTorque =
    "has no torque column (_tau), and estimator.contact.force_source is joint_torques (use "
    "foot_sensor or contact_flag with a contacts.csv)";

[[noreturn]] void fail_joint_column(const CsvReader& csv, const std::string& base,
                                    const char* what) {
  throw DatasetError(csv.path() + ":1: joint " + base + " " + what);
}

[[noreturn]] void fail_no_joint(const CsvReader& csv, const std::string& joint,
                                const std::string& leg, const std::vector<std::string>& bases) {
  std::string tried;
  for (const std::string& b : bases) {
    if (!tried.empty()) tried += ", ";
    tried += b;
    tried += "_q";
  }
  throw DatasetError(csv.path() + ":1: no column for the config's joint " + joint + " of leg " +
                     leg + " (looked for " + tried + ")");
}

}  // namespace

int CsvStream::required_column(const std::string& name) const {
  const int c = csv_.column(name);
  if (c < 0) throw DatasetError(csv_.path() + ":1: no column '" + name + "'");
  return c;
}

void RefusalLog::add(long& counter, const std::string& message) {
  ++counter;
  ++messages;
  if (first_messages.size() < kMaxMessages) first_messages.push_back(message);
  if (on_message) on_message(message);
}

// ---------------------------------------------------------------------------------------------

ImuStream::ImuStream(const std::string& path, RefusalLog& log) : CsvStream(path, log) {
  const char* names[7] = {"time_ns", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
  for (int i = 0; i < 7; ++i) col_[static_cast<std::size_t>(i)] = required_column(names[i]);
}

bool ImuStream::next(ImuSample& out) {
  bool ok = false;
  while (csv_.next_numbers(col_[0], time_, values_, ok)) {
    ++stats_.rows;
    TimeNs t = time_;
    double v[6];
    if (ok) {
      if (!time_in_order(csv_, t, log_, last_ns_, have_last_)) continue;
      for (int i = 0; i < 6; ++i) v[i] = values_[static_cast<std::size_t>(col_[i + 1])];
    } else {
      // Not every field a number: the columns of the IMU alone, each checked and reported.
      csv_.split_last(fields_);
      if (!row_width(csv_, fields_, log_)) continue;
      if (!row_time(csv_, fields_[static_cast<std::size_t>(col_[0])], log_, last_ns_, have_last_,
                    t))
        continue;
      bool parsed = true, non_finite = false;
      for (int i = 0; i < 6 && parsed; ++i)
        parsed = row_number(csv_, fields_, col_[static_cast<std::size_t>(i) + 1], log_, non_finite,
                            v[i]);
      if (!parsed) continue;
    }
    if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) &&
          std::isfinite(v[3]) && std::isfinite(v[4]) && std::isfinite(v[5]))) {
      log_.add(log_.non_finite, csv_.where() + ": a NaN or infinite IMU value; row refused");
      continue;
    }
    out.time_ns = t;
    out.angular_rate = Vec3(v[0], v[1], v[2]);
    out.specific_force = Vec3(v[3], v[4], v[5]);
    take(t);
    return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------

JointStream::JointStream(const std::string& path, const config::RobotConfig& robot, RefusalLog& log)
    : CsvStream(path, log) {
  num_legs_ = robot.robot.num_legs;
  time_col_ = required_column("time_ns");
  const bool need_tau = robot.estimator.contact.force_source == ContactForceSource::kJointTorques;
  std::vector<bool> used(csv_.header().size(), false);
  used[static_cast<std::size_t>(time_col_)] = true;
  for (int l = 0; l < num_legs_; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    const LegModel& leg = robot.robot.legs[lu];
    joints_per_leg_[lu] = leg.num_joints;
    for (int j = 0; j < leg.num_joints; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const std::string& joint = robot.joint_names[lu][ju];
      int owners = 0;
      for (int l2 = 0; l2 < num_legs_; ++l2)
        for (const std::string& n : robot.joint_names[static_cast<std::size_t>(l2)])
          owners += n == joint ? 1 : 0;
      std::vector<std::string> bases = {leg_name(robot, l) + "_" + joint};
      if (owners == 1) bases.push_back(joint);
      bases.push_back(leg_name(robot, l) + "_" + std::to_string(j));
      Column& c = col_[lu][ju];
      for (const std::string& b : bases) {
        if (csv_.column(b + "_q") < 0) continue;
        c.q = csv_.column(b + "_q");
        c.qd = csv_.column(b + "_qd");
        c.tau = csv_.column(b + "_tau");
        if (c.qd < 0) fail_joint_column(csv_, b, kNoVelocity);
        if (need_tau && c.tau < 0) fail_joint_column(csv_, b, kNoTorque);
        break;
      }
      if (c.q < 0) fail_no_joint(csv_, joint, leg_name(robot, l), bases);
      for (int k : {c.q, c.qd, c.tau})
        if (k >= 0) used[static_cast<std::size_t>(k)] = true;
    }
  }
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i])
      log_.add(log_.unknown_columns, csv_.path() + ":1: column '" + csv_.header()[i] +
                                         "' names no joint of the config; ignored");
  }
}

bool JointStream::next(JointRow& out) {
  bool ok = false;
  while (csv_.next_numbers(time_col_, time_, values_, ok)) {
    ++stats_.rows;
    TimeNs t = time_;
    if (ok) {
      if (!time_in_order(csv_, t, log_, last_ns_, have_last_)) continue;
    } else {
      // Not every field a number (a column of text the config does not use, or a bad value):
      // the columns the config uses alone, each checked and reported.
      csv_.split_last(fields_);
      if (!row_width(csv_, fields_, log_)) continue;
      if (!row_time(csv_, fields_[static_cast<std::size_t>(time_col_)], log_, last_ns_, have_last_,
                    t))
        continue;
      bool parsed = true, non_finite = false;
      for (int l = 0; l < num_legs_ && parsed; ++l) {
        const auto lu = static_cast<std::size_t>(l);
        for (int j = 0; j < joints_per_leg_[lu] && parsed; ++j) {
          const Column& c = col_[lu][static_cast<std::size_t>(j)];
          for (const int k : {c.q, c.qd, c.tau})
            if (parsed && k >= 0)
              parsed = row_number(csv_, fields_, k, log_, non_finite,
                                  values_[static_cast<std::size_t>(k)]);
        }
      }
      if (!parsed) continue;
    }
    bool finite = true;
    for (int l = 0; l < num_legs_; ++l) {
      const auto lu = static_cast<std::size_t>(l);
      LegJointSample& s = out.legs[lu];
      for (int j = 0; j < joints_per_leg_[lu]; ++j) {
        const Column& c = col_[lu][static_cast<std::size_t>(j)];
        s.position[j] = values_[static_cast<std::size_t>(c.q)];
        s.velocity[j] = values_[static_cast<std::size_t>(c.qd)];
        s.torque[j] = c.tau >= 0 ? values_[static_cast<std::size_t>(c.tau)] : 0.0;
        finite = finite && std::isfinite(s.position[j]) && std::isfinite(s.velocity[j]) &&
                 std::isfinite(s.torque[j]);
      }
    }
    if (!finite) {
      log_.add(log_.non_finite, csv_.where() + ": a NaN or infinite joint value; row refused");
      continue;
    }
    out.time_ns = t;
    take(t);
    return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------

ContactStream::ContactStream(const std::string& path, const config::RobotConfig& robot,
                             RefusalLog& log)
    : CsvStream(path, log), source_(robot.estimator.contact.force_source) {
  num_legs_ = robot.robot.num_legs;
  time_col_ = required_column("time_ns");
  const char* suffix = source_ == ContactForceSource::kContactFlag ? "_contact" : "_fz";
  for (int l = 0; l < num_legs_; ++l) {
    const std::string name = leg_name(robot, l) + suffix;
    col_[static_cast<std::size_t>(l)] = csv_.column(name);
    if (col_[static_cast<std::size_t>(l)] < 0)
      throw DatasetError(
          csv_.path() + ":1: no column '" + name + "' for leg " + leg_name(robot, l) +
          " (estimator.contact.force_source: " +
          (source_ == ContactForceSource::kContactFlag ? "contact_flag" : "foot_sensor") + ")");
  }
}

bool ContactStream::next(ContactRow& out) {
  while (csv_.next(fields_)) {
    ++stats_.rows;
    if (!row_width(csv_, fields_, log_)) continue;
    TimeNs t = 0;
    if (!row_time(csv_, fields_[static_cast<std::size_t>(time_col_)], log_, last_ns_, have_last_,
                  t))
      continue;
    bool ok = true, non_finite = false;
    for (int l = 0; l < num_legs_ && ok; ++l) {
      const auto lu = static_cast<std::size_t>(l);
      double v = 0.0;
      ok = row_number(csv_, fields_, col_[lu], log_, non_finite, v);
      if (!ok) break;
      if (source_ == ContactForceSource::kContactFlag && !(v == 0.0 || v == 1.0)) {
        log_.add(log_.malformed, csv_.where() + ": column " +
                                     csv_.header()[static_cast<std::size_t>(col_[lu])] +
                                     ": a contact flag is 0 or 1; row refused");
        ok = false;
        break;
      }
      out.normal_force[lu] = v;
      out.flag[lu] = v == 1.0;
    }
    if (!ok) continue;
    if (non_finite) {
      log_.add(log_.non_finite, csv_.where() + ": a NaN or infinite contact value; row refused");
      continue;
    }
    out.time_ns = t;
    take(t);
    return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------

CorrectionStream::CorrectionStream(const std::string& path, RefusalLog& log)
    : CsvStream(path, log) {
  std::vector<std::string> names = {"arrival_ns", "source", "t_start_ns", "t_end_ns", "tx", "ty",
                                    "tz",         "qw",     "qx",         "qy",       "qz"};
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) {
      std::string name(1, 'c');
      name.push_back(static_cast<char>('0' + r));
      name.push_back(static_cast<char>('0' + c));
      names.push_back(name);
    }
  for (const std::string& n : names) col_.push_back(required_column(n));
}

bool CorrectionStream::next(TimedCorrection& out) {
  while (csv_.next(fields_)) {
    ++stats_.rows;
    if (!row_width(csv_, fields_, log_)) continue;
    const auto field = [&](std::size_t i) { return fields_[static_cast<std::size_t>(col_[i])]; };
    TimeNs arrival = 0;
    if (!row_time(csv_, field(0), log_, last_ns_, have_last_, arrival, true)) continue;
    Correction c;
    const std::string_view source = field(1);
    if (source == "vo") {
      c.source = CorrectionSource::kVisualOdometry;
    } else if (source == "aicp") {
      c.source = CorrectionSource::kAicp;
    } else {
      log_.add(log_.malformed, csv_.where() + ": source '" + std::string(source) +
                                   "' is neither vo nor aicp; row refused");
      continue;
    }
    if (!parse_int64(field(2), c.t_start_ns) || !parse_int64(field(3), c.t_end_ns)) {
      log_.add(log_.malformed, csv_.where() +
                                   ": t_start_ns / t_end_ns are not whole numbers; "
                                   "row refused");
      continue;
    }
    double v[7 + 21];
    bool ok = true, non_finite = false;
    for (std::size_t i = 0; i < 28 && ok; ++i)
      ok = row_number(csv_, fields_, col_[4 + i], log_, non_finite, v[i]);
    if (!ok) continue;
    if (non_finite) {
      log_.add(log_.non_finite, csv_.where() + ": a NaN or infinite correction value; refused");
      continue;
    }
    c.translation = Vec3(v[0], v[1], v[2]);
    c.rotation = Quat(v[3], v[4], v[5], v[6]);
    std::size_t k = 7;
    for (int r = 0; r < 6; ++r)
      for (int col = r; col < 6; ++col) {
        c.covariance(r, col) = v[k];
        c.covariance(col, r) = v[k];
        ++k;
      }
    c.sequence = next_sequence_[static_cast<int>(c.source)]++;
    out.arrival_ns = arrival;
    out.correction = c;
    take(arrival);
    return true;
  }
  return false;
}

}  // namespace legato::offline
