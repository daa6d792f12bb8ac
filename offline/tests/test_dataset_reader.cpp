// The dataset reader of legato-estimate (docs/dataset.md): rows parsed exactly, bad rows refused
// with file:line and counted, a dataset that cannot be used refused with a message naming what
// is missing, joints held at the IMU's samples as the firmware's assembly holds them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "legato/config/robot_config.hpp"
#include "legato/estimator/kinematics.hpp"
#include "legato/offline/dataset.hpp"
#include "legato/offline/naive_odometry.hpp"
#include "legato/offline/truth_stream.hpp"

namespace legato::offline {
namespace {

namespace fs = std::filesystem;

const config::RobotConfig& hyq() {
  static const config::RobotConfig c =
      config::load_robot_config(std::string(LEGATO_SOURCE_DIR) + "/config/hyq.yaml");
  return c;
}

class DatasetDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("legato_dataset_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("dataset.yaml", "format_version: 2\ndescription: test\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  RefusalLog log_;
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
  }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// joints.csv of HyQ with `rows` rows every `period_ns` from t0, all joints at q = 0.1.
  static std::string joints_csv(int rows, long long t0, long long period_ns) {
    std::string s = "time_ns";
    for (const char* leg : {"LF", "RF", "LH", "RH"})
      for (const char* j : {"HAA", "HFE", "KFE"})
        for (const char* f : {"q", "qd", "tau"}) s += std::string(",") + leg + "_" + j + "_" + f;
    s += "\n";
    for (int r = 0; r < rows; ++r) {
      s += std::to_string(t0 + r * period_ns);
      for (int k = 0; k < 36; ++k) s += ",0.1";
      s += "\n";
    }
    return s;
  }
  fs::path dir_;
};

TEST(ParseNumbers, ExactDoublesAndWholeFieldsOnly) {
  double d = 0.0;
  ASSERT_TRUE(parse_double("0.1", d));
  EXPECT_EQ(d, 0.1);
  ASSERT_TRUE(parse_double("-1.2345678901234567e-05", d));
  EXPECT_EQ(d, -1.2345678901234567e-05);
  EXPECT_FALSE(parse_double("", d));
  EXPECT_FALSE(parse_double("1.2x", d));
  EXPECT_FALSE(parse_double("1e999", d));  // out of range is malformed, not infinity
  std::int64_t i = 0;
  ASSERT_TRUE(parse_int64("1629990466036102912", i));
  EXPECT_EQ(i, 1629990466036102912LL);
  EXPECT_FALSE(parse_int64("99999999999999999999", i));
  EXPECT_FALSE(parse_int64("1.5", i));
}

TEST_F(DatasetDir, ImuRowsRefusedWithFileAndLineAndCounted) {
  write("imu.csv",
        "time_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n"
        "1000,0,0,0,0,0,9.8\n"
        "2000,0,0,0,0,0\n"         // line 3: a field short
        "3000,0,nan,0,0,0,9.8\n"   // line 4: NaN
        "500,0,0,0,0,0,9.8\n"      // line 5: goes back
        "4000,0,zero,0,0,0,9.8\n"  // line 6: not a number
        "5000,0.5,0,0,0,0,9.8\n");
  RefusalLog log;
  ImuStream imu(path("imu.csv"), log);
  ImuSample s;
  ASSERT_TRUE(imu.next(s));
  EXPECT_EQ(s.time_ns, 1000);
  ASSERT_TRUE(imu.next(s));
  EXPECT_EQ(s.time_ns, 5000);
  EXPECT_EQ(s.angular_rate.x(), 0.5);
  EXPECT_FALSE(imu.next(s));
  EXPECT_EQ(imu.stats().rows, 6);
  EXPECT_EQ(imu.stats().used, 2);
  EXPECT_EQ(log.malformed, 2);
  EXPECT_EQ(log.non_finite, 1);
  EXPECT_EQ(log.time_not_increasing, 1);
  ASSERT_EQ(log.first_messages.size(), 4u);
  EXPECT_NE(log.first_messages[0].find("imu.csv:3: 6 fields, the header has 7"), std::string::npos)
      << log.first_messages[0];
  EXPECT_NE(log.first_messages[1].find("imu.csv:4: a NaN"), std::string::npos);
  EXPECT_NE(log.first_messages[2].find("imu.csv:5: time 500 ns is not after"), std::string::npos);
  EXPECT_NE(log.first_messages[3].find("imu.csv:6: column gyro_y: 'zero' is not a number"),
            std::string::npos)
      << log.first_messages[3];
}

TEST_F(DatasetDir, AMissingImuColumnIsADatasetError) {
  write("imu.csv", "time_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y\n1,0,0,0,0,0\n");
  RefusalLog log;
  try {
    ImuStream imu(path("imu.csv"), log);
    FAIL() << "no error";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.csv:1: no column 'accel_z'"), std::string::npos)
        << e.what();
  }
}

TEST_F(DatasetDir, JointColumnsByNameAndUnknownOnesCounted) {
  // Columns by the config's LEG_JOINT names, in another order, with one extra column.
  std::string header = "time_ns,extra_sensor";
  std::string row = "7000,42";
  for (const char* leg : {"RH", "LH", "RF", "LF"})
    for (const char* j : {"KFE", "HFE", "HAA"}) {
      header += std::string(",") + leg + "_" + j + "_q," + leg + "_" + j + "_qd," + leg + "_" + j +
                "_tau";
      row += std::string(",") +
             (std::string(leg) == "LF" && std::string(j) == "KFE" ? "-1.5" : "0") + ",0,0";
    }
  // A second row whose unused column is text: read through the column-by-column path.
  std::string row2 = row;
  row2.replace(0, 7, "8000,ok");
  write("joints.csv", header + "\n" + row + "\n" + row2 + "\n");
  RefusalLog log;
  JointStream js(path("joints.csv"), hyq(), log);
  EXPECT_EQ(log.unknown_columns, 1);
  EXPECT_NE(log.first_messages.at(0).find("'extra_sensor' names no joint"), std::string::npos);
  JointRow r;
  ASSERT_TRUE(js.next(r));
  EXPECT_EQ(r.time_ns, 7000);
  EXPECT_EQ(r.legs[0].position[2], -1.5);  // LF is leg 0, KFE its joint 2
  EXPECT_EQ(r.legs[0].position[0], 0.0);
  ASSERT_TRUE(js.next(r));
  EXPECT_EQ(r.time_ns, 8000);
  EXPECT_EQ(r.legs[0].position[2], -1.5);
  EXPECT_EQ(log.total_rows(), 0);
}

TEST_F(DatasetDir, AJointOfTheConfigWithoutAColumnIsNamed) {
  std::string csv = joints_csv(2, 0, 1000);
  const std::size_t at = csv.find("RH_KFE_q");
  csv.replace(at, 8, "RH_KNE_q");
  write("joints.csv", csv);
  RefusalLog log;
  try {
    JointStream js(path("joints.csv"), hyq(), log);
    FAIL() << "no error";
  } catch (const DatasetError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("joints.csv:1: no column for the config's joint KFE of leg RH"), m.npos) << m;
    EXPECT_NE(m.find("RH_KFE_q"), m.npos) << m;
  }
}

TEST_F(DatasetDir, JointsAreHeldAtTheImuSamplesAndGoStaleAfterTheirAge) {
  // IMU at 1 kHz, joints at 100 Hz for 30 ms, then none: the legs go stale 25 ms after the last
  // joint row (2.5 joint periods).
  std::string imu = "time_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n";
  for (int k = 0; k < 80; ++k) imu += std::to_string(1'000'000 * k) + ",0,0,0,0,0,9.8\n";
  write("imu.csv", imu);
  write("joints.csv", joints_csv(4, 0, 10'000'000));
  write("dataset.yaml", "format_version: 2\njoint_rate_hz: 100\n");
  RefusalLog log;
  const DatasetInfo info = read_dataset_info(dir_.string());
  SampleAssembly a(hyq(), info, {}, log);
  EXPECT_DOUBLE_EQ(a.max_joint_age_s(), 0.025);
  ImuSample s;
  JointSample j;
  int k = 0, stale_from = -1;
  while (a.next(s, j)) {
    if (k == 15) {
      EXPECT_EQ(j.time_ns, 10'000'000);  // the row at 10 ms held until 20 ms
    }
    if (!j.legs[0].valid && stale_from < 0) stale_from = k;
    EXPECT_EQ(j.legs[3].valid, j.legs[0].valid);
    ++k;
  }
  EXPECT_EQ(k, 80);
  EXPECT_EQ(stale_from, 56);  // last row at 30 ms + 25 ms: valid through 55 ms
  EXPECT_EQ(a.samples_without_joints(), 80 - 56);
}

TEST_F(DatasetDir, ContactFlagsAreZeroOrOne) {
  config::RobotConfig robot = hyq();
  robot.estimator.contact.force_source = ContactForceSource::kContactFlag;
  write("contacts.csv",
        "time_ns,LF_contact,RF_contact,LH_contact,RH_contact\n1,1,0,1,1\n2,1,0.5,1,1\n3,0,0,1,1\n");
  RefusalLog log;
  ContactStream c(path("contacts.csv"), robot, log);
  ContactRow r;
  ASSERT_TRUE(c.next(r));
  EXPECT_TRUE(r.flag[0]);
  EXPECT_FALSE(r.flag[1]);
  ASSERT_TRUE(c.next(r));
  EXPECT_EQ(r.time_ns, 3);
  EXPECT_FALSE(r.flag[0]);
  EXPECT_EQ(log.malformed, 1);
  EXPECT_NE(log.first_messages.at(0).find("contacts.csv:3: column RF_contact"), std::string::npos);
}

TEST_F(DatasetDir, FootSensorWithoutContactsCsvIsRefused) {
  config::RobotConfig robot = hyq();
  robot.estimator.contact.force_source = ContactForceSource::kFootSensor;
  write("imu.csv", "time_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n1,0,0,0,0,0,9.8\n");
  write("joints.csv", joints_csv(2, 0, 1000));
  RefusalLog log;
  try {
    SampleAssembly a(robot, read_dataset_info(dir_.string()), {}, log);
    FAIL() << "no error";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("no contacts.csv, and estimator.contact.force_source is "
                                         "foot_sensor"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(DatasetDir, DatasetYamlIsChecked) {
  fs::remove(dir_ / "dataset.yaml");
  EXPECT_THROW(read_dataset_info(dir_.string()), DatasetError);
  write("dataset.yaml", "format_version: 7\n");
  try {
    read_dataset_info(dir_.string());
    FAIL() << "no error";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("dataset.yaml:1: format_version: must be 1 or 2"),
              std::string::npos)
        << e.what();
  }
  write("dataset.yaml", "format_version: 2\nimu_rate_hz: -5\n");
  EXPECT_THROW(read_dataset_info(dir_.string()), DatasetError);
  EXPECT_THROW(read_dataset_info((dir_ / "nothing").string()), DatasetError);
}

TEST_F(DatasetDir, TruthIsInterpolatedAndExactWhereItWasSampled) {
  write("truth.tum",
        "# t x y z qx qy qz qw\n"
        "1629990466.000000000 0 0 0 0 0 0 1\n"
        "1629990466.010000000 1 0 0 0 0 0.7071067811865476 0.7071067811865476\n"
        "1629990466.500000000 2 0 0 0 0 0 1\n"  // a gap of 0.49 s: no truth inside it
        "bad row\n");
  RefusalLog log;
  TruthStream t(path("truth.tum"), log);
  eval::PosePoint p;
  ASSERT_TRUE(t.at(1629990466000000000LL, p));
  EXPECT_EQ(p.position.x(), 0.0);
  ASSERT_TRUE(t.at(1629990466005000000LL, p));
  EXPECT_NEAR(p.position.x(), 0.5, 1e-12);
  EXPECT_NEAR(2.0 * std::atan2(p.orientation.z(), p.orientation.w()), M_PI / 4, 1e-9);
  ASSERT_TRUE(t.at(1629990466010000000LL, p));
  EXPECT_EQ(p.time_ns, 1629990466010000000LL);  // the nanoseconds exactly, not via a double
  EXPECT_EQ(p.position.x(), 1.0);
  EXPECT_FALSE(t.at(1629990466200000000LL, p));
  ASSERT_TRUE(t.at(1629990466500000000LL, p));
  EXPECT_EQ(p.position.x(), 2.0);
  EXPECT_FALSE(t.at(1629990467000000000LL, p));
  EXPECT_EQ(log.malformed, 1);
}

TEST_F(DatasetDir, NaiveOdometryHoldsTheStanceFootAndMovesTheBaseByTheLegs) {
  // HyQ with an attitude filter reading level, a stance foot that changes at 20 ms, and the
  // stance leg's knee bending from 20 ms on: the base moves by what the knee does to the foot.
  write("orientation.csv", "time_ns,qw,qx,qy,qz\n0,1,0,0,0\n");
  write("contacts.csv",
        "time_ns,LF_fz,RF_fz,LH_fz,RH_fz\n0,300,100,100,100\n20000000,100,300,100,100\n");
  NaiveOdometry naive(hyq(), read_dataset_info(dir_.string()), log_);
  JointSample j;
  for (int l = 0; l < 4; ++l)
    j.legs[static_cast<std::size_t>(l)].position = hyq().nominal_q[static_cast<std::size_t>(l)];
  eval::PosePoint p0, p1, p2;
  ASSERT_TRUE(naive.update(j, 0, p0));
  EXPECT_LT(p0.position.norm(), 1e-12);          // the base starts at the origin
  ASSERT_TRUE(naive.update(j, 20'000'000, p1));  // RF takes over: nothing moved
  EXPECT_LT((p1.position - p0.position).norm(), 1e-12);
  // RF's knee bends by 0.1 rad: the base moves opposite to what that does to the foot.
  JointSample bent = j;
  bent.legs[1].position[2] += 0.1;
  ASSERT_TRUE(naive.update(bent, 30'000'000, p2));
  LegKinematics a, b;
  leg_forward_kinematics(hyq().robot.legs[1], j.legs[1].position, a);
  leg_forward_kinematics(hyq().robot.legs[1], bent.legs[1].position, b);
  EXPECT_LT((p2.position - p1.position + (b.foot_position - a.foot_position)).norm(), 1e-12);
  EXPECT_GT((p2.position - p1.position).norm(), 0.01);
  EXPECT_EQ(log_.total_rows(), 0);
}

}  // namespace
}  // namespace legato::offline
