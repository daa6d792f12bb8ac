// The `drivers:` section: what a small valid file loads to, the default when it is absent, and
// every kind of mistake, each reported with its file, line and key. Broken files are the valid
// ones below with one edit that keeps their line numbers.
#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <string_view>

#include "legato/config/load_config.hpp"

namespace legato::config {
namespace {

using namespace legato::drivers;

constexpr double kDeg = std::numbers::pi / 180.0;

// clang-format off
const std::string kRobot =             // line
R"(robot:
  name: test_bot
  total_mass: 10.0
  imu: {xyz: [0, 0, 0.05]}
  legs:
    - name: A
      joints:
        - {name: j1, origin: {xyz: [0.1, 0.1, 0]}, axis: [1, 0, 0]}
        - {name: j2, origin: {xyz: [0, 0, -0.05]}, axis: [0, 1, 0]}
      foot: {xyz: [0, 0, -0.2]}
    - name: B
      joints:
        - {name: j1, origin: {xyz: [0.1, -0.1, 0]}, axis: [1, 0, 0]}
        - {name: j2, origin: {xyz: [0, 0, -0.05]}, axis: [0, 1, 0]}
      foot: {xyz: [0, 0, -0.2]}
)";
const std::string kMit = kRobot +
R"(drivers:
  buses:
    - {name: imu, interface: can0, fd: true}
    - {name: legs, interface: can1}
  imu:
    bus: imu
    protocol: legato_fd
    legato_fd: {can_id: 0x010}
  joints:
    protocol: mit
    defaults: {velocity_range_rad_s: [-30, 30]}
    motors:
      - {leg: A, joint: j1, bus: legs, motor_id: 1}
      - {leg: A, joint: j2, bus: legs, motor_id: 2}
      - {leg: B, joint: j1, bus: legs, motor_id: 3}
      - {leg: B, joint: j2, bus: legs, motor_id: 4, direction: -1, gear_ratio: 2, position_offset_deg: 90}
)";
const std::string kCanopen = kRobot +
R"(drivers:
  buses:
    - {name: imu, interface: can0}
    - {name: legs, interface: can1}
  imu:
    bus: imu
    protocol: xsens_mti
    xsens: {parts: [sample_time, rate_of_turn, acceleration]}
  joints:
    protocol: canopen402
    defaults: {counts_per_rev: 4096, rated_torque_nm: 2.0}
    motors:
      - {leg: A, joint: j1, bus: legs, node_id: 1}
      - {leg: A, joint: j2, bus: legs, node_id: 2}
      - {leg: B, joint: j1, bus: legs, node_id: 3}
      - leg: B
        joint: j2
        bus: legs
        node_id: 4
        tpdos:
          - pdo: 1
            objects:
              - {object: position_actual, offset: 0}
              - {object: torque_actual, offset: 4}
          - pdo: 4
            cob_id: 0x3F0
            objects: [{object: velocity_actual, offset: 0, type: int16}]
)";
// clang-format on
constexpr int kLineBusImu = 18;
constexpr int kLineBusLegs = 19;
constexpr int kLineImuBus = 21;
constexpr int kLineImuProtocol = 22;
constexpr int kLineLegatoFd = 23;
constexpr int kLineJointsProtocol = 25;
constexpr int kLineDefaults = 26;
constexpr int kLineMotors = 27;
constexpr int kLineMotor0 = 28;
constexpr int kLineMotor1 = 29;
constexpr int kLineMotor3 = 31;
// kCanopen
constexpr int kLineXsens = 23;
constexpr int kLineCoDefaults = 26;
constexpr int kLineCoMotor1 = 29;
constexpr int kLineCoTpdos = 35;
constexpr int kLineCoObject1 = 39;
constexpr int kLineCoTpdo1 = 40;
constexpr int kLineCoObjectVel = 42;

std::string edit(const std::string& base, int line, std::string_view from, std::string_view to) {
  std::size_t start = 0;
  for (int l = 1; l < line; ++l) start = base.find('\n', start) + 1;
  const std::size_t at = base.find(from, start);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found after line " << line;
  if (at == std::string::npos) return base;
  std::string out = base;
  out.replace(at, from.size(), to);
  return out;
}

ConfigError load_error(const std::string& yaml) {
  try {
    (void)load_config_from_string(yaml, "broken.yaml");
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error:\n" << yaml;
  return {"", 0, "", ""};
}

#define EXPECT_CONFIG_ERROR(error, expected_line, expected_key, message_part)   \
  do {                                                                          \
    const ConfigError& e_ = (error);                                            \
    EXPECT_EQ(e_.file(), "broken.yaml") << e_.what();                           \
    EXPECT_EQ(e_.line(), (expected_line)) << e_.what();                         \
    EXPECT_EQ(e_.key(), (expected_key)) << e_.what();                           \
    EXPECT_NE(e_.message().find(message_part), std::string::npos) << e_.what(); \
  } while (false)

TEST(DriversSection, MitFileLoads) {
  const LegatoConfig cfg = load_config_from_string(kMit, "mit.yaml");
  EXPECT_TRUE(cfg.has_drivers_section);
  const DriversConfig& d = cfg.drivers;
  ASSERT_EQ(d.buses.size(), 2u);
  EXPECT_EQ(d.buses[0],
            (BusConfig{"imu", "can0", true, kDefaultRxBufferBytes, RxTimestamps::kSoftware}));
  EXPECT_EQ(d.buses[1].interface, "can1");
  EXPECT_FALSE(d.buses[1].fd);
  EXPECT_EQ(d.imu.bus, 0);
  EXPECT_EQ(d.imu.protocol, ImuProtocol::kLegatoFd);
  EXPECT_EQ(d.imu.legato_fd.can_id, 0x010u);
  EXPECT_EQ(d.imu.rate_hz, 1000.0);
  EXPECT_EQ(d.joints.protocol, JointProtocol::kMit);
  EXPECT_EQ(d.joints.max_age_s, 0.003);
  ASSERT_EQ(d.joints.mit.size(), 4u);
  EXPECT_TRUE(d.joints.canopen.empty());
  const MitMotorConfig& m0 = d.joints.mit[0];
  EXPECT_EQ(m0.map.leg, 0);
  EXPECT_EQ(m0.map.joint, 0);
  EXPECT_EQ(m0.map.bus, 1);
  EXPECT_EQ(m0.motor_id, 1);
  EXPECT_EQ(m0.velocity_min, -30.0);  // from defaults
  EXPECT_EQ(m0.velocity_max, 30.0);
  EXPECT_EQ(m0.position_max, 12.5);  // built-in default
  const MitMotorConfig& m3 = d.joints.mit[3];
  EXPECT_EQ(m3.map.leg, 1);
  EXPECT_EQ(m3.map.joint, 1);
  EXPECT_EQ(m3.map.direction, -1.0);
  EXPECT_EQ(m3.map.gear_ratio, 2.0);
  EXPECT_DOUBLE_EQ(m3.map.position_offset, 90 * kDeg);
}

TEST(DriversSection, CanopenFileLoads) {
  const DriversConfig d = load_config_from_string(kCanopen, "co.yaml").drivers;
  EXPECT_EQ(d.imu.protocol, ImuProtocol::kXsensMti);
  EXPECT_TRUE(d.imu.xsens.use_sample_time);
  EXPECT_FALSE(d.imu.xsens.use_group_counter);
  EXPECT_FALSE(d.imu.xsens.use_status_word);
  EXPECT_EQ(d.joints.protocol, JointProtocol::kCanopen402);
  ASSERT_EQ(d.joints.canopen.size(), 4u);
  const Cia402DriveConfig& c0 = d.joints.canopen[0];
  EXPECT_EQ(c0.node_id, 1);
  EXPECT_EQ(c0.counts_per_rev, 4096.0);
  EXPECT_EQ(c0.velocity_units_per_rev_s, 4096.0);  // counts per second unless given
  EXPECT_EQ(c0.rated_torque_nm, 2.0);
  Cia402DriveConfig expected = c0;
  set_default_tpdos(expected);  // no tpdos given: the default mapping
  EXPECT_EQ(c0.tpdos, expected.tpdos);
  EXPECT_EQ(c0.tpdos[0].cob_id, 0x181u);
  const Cia402DriveConfig& c3 = d.joints.canopen[3];
  ASSERT_EQ(c3.num_tpdos, 2);
  EXPECT_EQ(c3.tpdos[0].cob_id, 0x184u);
  EXPECT_EQ(c3.tpdos[0].length, 6);  // position 0..3 + torque 4..5
  ASSERT_EQ(c3.tpdos[0].num_entries, 2);
  EXPECT_EQ(c3.tpdos[0].entries[1], (PdoEntry{Cia402Object::kTorqueActual, PdoType::kInt16, 4}));
  EXPECT_EQ(c3.tpdos[1].cob_id, 0x3F0u);
  EXPECT_EQ(c3.tpdos[1].length, 2);
  EXPECT_EQ(c3.tpdos[1].entries[0], (PdoEntry{Cia402Object::kVelocityActual, PdoType::kInt16, 0}));
}

TEST(DriversSection, AbsentSectionKeepsTheHyqDefault) {
  const LegatoConfig cfg = load_config_from_string(kRobot, "robot_only.yaml");
  EXPECT_FALSE(cfg.has_drivers_section);
  EXPECT_EQ(cfg.drivers, DriversConfig{});
  ASSERT_EQ(cfg.drivers.buses.size(), 5u);
  EXPECT_EQ(cfg.drivers.joints.mit.size(), 12u);
}

TEST(DriversSection, BusErrors) {
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusLegs, "name: legs", "name: imu")), kLineBusLegs,
                      "drivers.buses[1].name", "duplicate bus name 'imu' (first used at line 18)");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusLegs, "can1", "can0")), kLineBusLegs,
                      "drivers.buses[1].interface", "interface 'can0' already has a bus");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusLegs, "can1", "a_very_long_name0")),
                      kLineBusLegs, "drivers.buses[1].interface", "1..15 characters");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusImu, "fd: true", "fd: yes")), kLineBusImu,
                      "drivers.buses[0].fd", "expected true or false, got 'yes'");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusLegs, "can1}", "can1, timestamps: kernel}")),
                      kLineBusLegs, "drivers.buses[1].timestamps",
                      "must be one of 'software', 'hardware', 'none' (got 'kernel')");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusLegs, "can1}", "can1, rx_buffer_bytes: -1}")),
                      kLineBusLegs, "drivers.buses[1].rx_buffer_bytes", "must be in 0..");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusLegs, "interface", "interfase")), kLineBusLegs,
                      "drivers.buses[1].interfase", "did you mean 'interface'");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, 17, "  buses:\n", "  busses:\n")), 17, "drivers.busses",
                      "unknown key 'busses'");
}

// Both buses over UDP (cannelloni); same line numbers as kMit.
const std::string kUdpImu =
    R"({name: imu, transport: cannelloni, local: "127.0.0.1:20000", remote: "127.0.0.1:20001", fd: true})";
const std::string kUdpLegs =
    R"({name: legs, transport: cannelloni, local: "0.0.0.0:20002", remote: "localhost:20003"})";
std::string udp_file() {
  return edit(edit(kMit, kLineBusImu, "{name: imu, interface: can0, fd: true}", kUdpImu),
              kLineBusLegs, "{name: legs, interface: can1}", kUdpLegs);
}

TEST(DriversSection, CannelloniBusesLoad) {
  const LegatoConfig cfg = load_config_from_string(udp_file(), "udp.yaml");
  const DriversConfig& d = cfg.drivers;
  ASSERT_EQ(d.buses.size(), 2u);
  EXPECT_EQ(d.buses[0].transport, BusTransport::kCannelloni);
  EXPECT_EQ(d.buses[0].local, (UdpEndpoint{"127.0.0.1", 20000}));
  EXPECT_EQ(d.buses[0].remote, (UdpEndpoint{"127.0.0.1", 20001}));
  EXPECT_TRUE(d.buses[0].interface.empty());
  EXPECT_TRUE(d.buses[0].fd);
  EXPECT_EQ(d.buses[1].local, (UdpEndpoint{"0.0.0.0", 20002}));
  EXPECT_EQ(d.buses[1].remote, (UdpEndpoint{"127.0.0.1", 20003}));  // localhost
  EXPECT_FALSE(d.buses[1].fd);
  // The socketcan default stays, and a plain (unquoted) scalar reads the same.
  const LegatoConfig plain = load_config_from_string(
      edit(kMit, kLineBusLegs, "{name: legs, interface: can1}",
           "{name: legs, transport: cannelloni, local: 127.0.0.1:20002, remote: 10.1.2.3:20003}"),
      "mixed.yaml");
  EXPECT_EQ(plain.drivers.buses[0].transport, BusTransport::kSocketcan);
  EXPECT_EQ(plain.drivers.buses[0].interface, "can0");
  EXPECT_EQ(plain.drivers.buses[1].local, (UdpEndpoint{"127.0.0.1", 20002}));
  EXPECT_EQ(plain.drivers.buses[1].remote, (UdpEndpoint{"10.1.2.3", 20003}));
  // Explicit socketcan is the default.
  EXPECT_EQ(load_config_from_string(edit(kMit, kLineBusLegs, "interface: can1",
                                         "transport: socketcan, interface: can1"),
                                    "ok.yaml")
                .drivers,
            load_config_from_string(kMit, "ok.yaml").drivers);
}

TEST(DriversSection, CannelloniBusErrors) {
  const std::string udp = udp_file();
  const int imu = kLineBusImu;
  const int legs = kLineBusLegs;
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "transport: cannelloni", "transport: canbus")), imu,
                      "drivers.buses[0].transport",
                      "must be one of 'socketcan', 'cannelloni' (got 'canbus')");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "fd: true", "fd: true, interface: can0")), imu,
                      "drivers.buses[0].interface", "a cannelloni bus has no interface");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, R"(, remote: "127.0.0.1:20001")", "")), imu,
                      "drivers.buses[0].remote", "missing required key");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, R"(local: "127.0.0.1:20000", )", "")), imu,
                      "drivers.buses[0].local", "missing required key");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20000", "127.0.0:20000")), imu,
                      "drivers.buses[0].local",
                      "'127.0.0' is not a dotted IPv4 address (like 192.168.0.3) or localhost");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20000", "127.0.0.01:20000")), imu,
                      "drivers.buses[0].local", "not a dotted IPv4 address");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20000", "256.0.0.1:20000")), imu,
                      "drivers.buses[0].local", "not a dotted IPv4 address");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20000", "gateway.local:20000")), imu,
                      "drivers.buses[0].local", "'gateway.local' is not a dotted IPv4");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20001", "127.0.0.1:70000")), imu,
                      "drivers.buses[0].remote", "the port must be 1..65535 (got '70000')");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20001", "127.0.0.1:0")), imu,
                      "drivers.buses[0].remote", "the port must be 1..65535 (got '0')");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20001", "127.0.0.1")), imu,
                      "drivers.buses[0].remote", "expected IPv4address:port");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20001", "0.0.0.0:20001")), imu,
                      "drivers.buses[0].remote", "unicast address, not 0.0.0.0");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "127.0.0.1:20001", "127.0.0.1:20000")), imu,
                      "drivers.buses[0].remote", "is the bus's own local endpoint");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "fd: true", "fd: true, timestamps: hardware")), imu,
                      "drivers.buses[0].timestamps", "a cannelloni bus has software or none");
  // Two buses on one local port: 0.0.0.0 overlaps every address.
  EXPECT_CONFIG_ERROR(load_error(edit(udp, legs, "0.0.0.0:20002", "0.0.0.0:20000")), legs,
                      "drivers.buses[1].local",
                      "UDP port 20000 is already bound by bus 'imu' (127.0.0.1:20000) (first used "
                      "at line 18)");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, legs, "0.0.0.0:20002", "127.0.0.1:20000")), legs,
                      "drivers.buses[1].local", "UDP port 20000 is already bound by bus 'imu'");
  (void)load_config_from_string(edit(udp, legs, "0.0.0.0:20002", "127.0.0.2:20000"), "ok.yaml");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, legs, "localhost:20003", "127.0.0.1:20001")), legs,
                      "drivers.buses[1].remote",
                      "remote 127.0.0.1:20001 already has a bus ('imu') (first used at line 18)");
  // socketcan keys and cannelloni keys do not mix.
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusLegs, "can1}", R"(can1, local: "1.2.3.4:5"})")),
                      kLineBusLegs, "drivers.buses[1].local", "is a key of transport: cannelloni");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineBusLegs, "can1}", R"(can1, remote: "1.2.3.4:5"})")), kLineBusLegs,
      "drivers.buses[1].remote", "is a key of transport: cannelloni");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineBusLegs, "interface: can1", "transport: socketcan")), kLineBusLegs,
      "drivers.buses[1].interface", "missing required key");
  EXPECT_CONFIG_ERROR(load_error(edit(udp, imu, "remote:", "remotes:")), imu,
                      "drivers.buses[0].remotes", "did you mean 'remote'");
}

TEST(DriversSection, ImuErrors) {
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineImuBus, "bus: imu", "bus: imux")), kLineImuBus,
                      "drivers.imu.bus", "no bus 'imux' in drivers.buses (buses: imu, legs)");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineImuProtocol, "legato_fd", "kvh")),
                      kLineImuProtocol, "drivers.imu.protocol",
                      "must be one of 'xsens_mti', 'legato_fd' (got 'kvh')");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineBusImu, "fd: true", "fd: false")), kLineImuBus,
                      "drivers.imu.bus", "bus 'imu' needs fd: true");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineLegatoFd, "0x010", "0x800")), kLineLegatoFd,
                      "drivers.imu.legato_fd.can_id", "must be in 0..2047 (0x7FF), got 0x800");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineLegatoFd, "0x010", "0x01G")), kLineLegatoFd,
                      "drivers.imu.legato_fd.can_id", "decimal or 0x hex");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineLegatoFd, "0x010}", "0x010, max_angular_rate: 0}")), kLineLegatoFd,
      "drivers.imu.legato_fd.max_angular_rate", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineImuProtocol, "protocol: legato_fd",
                                      "protocol: legato_fd\n    rate_hz: 0")),
                      kLineImuProtocol + 1, "drivers.imu.rate_hz", "must be > 0");
  // 29-bit ids when asked for.
  const LegatoConfig ext = load_config_from_string(
      edit(kMit, kLineLegatoFd, "{can_id: 0x010}", "{can_id: 0x1ABCDE01, extended_id: true}"),
      "ext.yaml");
  EXPECT_EQ(ext.drivers.imu.legato_fd.can_id, 0x1ABCDE01u);
  EXPECT_TRUE(ext.drivers.imu.legato_fd.extended_id);
}

TEST(DriversSection, XsensErrors) {
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineXsens, "[sample_time, rate_of_turn, acceleration]",
                      "[sample_time, rate_of_turn]")),
      kLineXsens, "drivers.imu.xsens.parts", "at least rate_of_turn and acceleration");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineXsens, "[sample_time,", "[sample_time, sample_time,")),
      kLineXsens, "drivers.imu.xsens.parts[1]", "listed twice");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineXsens, "{parts:", "{acceleration_id: 0x032, parts:")),
      kLineXsens, "drivers.imu.xsens.acceleration_id", "same CAN id 0x032 as rate_of_turn_id");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineXsens, "{parts:", "{sample_time_tick_s: 1.5e-10, parts:")),
      kLineXsens, "drivers.imu.xsens.sample_time_tick_s", "whole number of nanoseconds");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineXsens, "{parts:", "{sample_time_wrap: 4294967297, parts:")),
      kLineXsens, "drivers.imu.xsens.sample_time_wrap", "must be in 0..4294967296");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineXsens, "{parts:", "{rate_of_turn_scale: -1, parts:")),
      kLineXsens, "drivers.imu.xsens.rate_of_turn_scale", "must be > 0");
  // The status word's id is free while the part is not in use ...
  const std::string shared =
      edit(kCanopen, kLineXsens, "{parts:", "{status_word_id: 0x032, parts:");
  EXPECT_NO_THROW((void)load_config_from_string(shared, "ok.yaml"));
  // ... and taken when it is.
  EXPECT_CONFIG_ERROR(
      load_error(edit(shared, kLineXsens, "acceleration]", "acceleration, status_word]")),
      kLineXsens, "drivers.imu.xsens.rate_of_turn_id", "same CAN id 0x032 as status_word_id");
  const DriversConfig tick =
      load_config_from_string(
          edit(kCanopen, kLineXsens, "{parts:", "{sample_time_tick_s: 1.0e-6, parts:"), "us.yaml")
          .drivers;
  EXPECT_EQ(tick.imu.xsens.sample_time_tick_ns, 1000);
}

TEST(DriversSection, JointErrors) {
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineJointsProtocol, "mit", "ethercat")),
                      kLineJointsProtocol, "drivers.joints.protocol",
                      "must be one of 'mit', 'canopen402'");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor0, "leg: A", "leg: C")), kLineMotor0,
                      "drivers.joints.motors[0].leg", "no leg 'C' in robot.legs (legs: A, B)");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor0, "joint: j1", "joint: j9")), kLineMotor0,
                      "drivers.joints.motors[0].joint", "leg A has no joint 'j9' (joints: j1, j2)");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor1, "joint: j2", "joint: j1")), kLineMotor1,
                      "drivers.joints.motors[1].joint",
                      "A.j1 already has a drive: drivers.joints.motors[0] (line 28)");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineMotor3, kMit.substr(kMit.find("      - {leg: B, joint: j2")), "")),
      kLineMotors, "drivers.joints.motors", "no drive for joint B.j2");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor0, "bus: legs", "bus: arms")), kLineMotor0,
                      "drivers.joints.motors[0].bus", "no bus 'arms'");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor0, "bus: legs, ", "")), kLineMotor0,
                      "drivers.joints.motors[0].bus",
                      "missing required key (give it here or in drivers.joints.defaults)");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineJointsProtocol, "protocol: mit",
                                      "protocol: mit\n    max_age_s: 2")),
                      kLineJointsProtocol + 1, "drivers.joints.max_age_s", "at most 1 s");
}

TEST(DriversSection, MitErrors) {
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor1, "motor_id: 2", "motor_id: 0")),
                      kLineMotor1, "drivers.joints.motors[1].motor_id", "in 1..255");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor1, "motor_id: 2", "motor_id: 1")),
                      kLineMotor1, "drivers.joints.motors[1].motor_id",
                      "CAN id 0x001 is already used on bus 'legs' by drivers.joints.motors[0]."
                      "motor_id (line 28)");
  // The same motor id on another bus is fine.
  EXPECT_NO_THROW((void)load_config_from_string(
      edit(kMit, kLineMotor1, "bus: legs, motor_id: 2", "bus: imu, motor_id: 1"), "ok.yaml"));
  // ... unless it is the id of a frame another device sends there: the IMU's 0x010.
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineMotor1, "bus: legs, motor_id: 2", "bus: imu, motor_id: 16")),
      kLineMotor1, "drivers.joints.motors[1].motor_id",
      "CAN id 0x010 is already used on bus 'imu' by drivers.imu.legato_fd.can_id (line 23)");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor3, "direction: -1", "direction: 0.5")),
                      kLineMotor3, "drivers.joints.motors[3].direction", "must be +1 or -1");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor3, "gear_ratio: 2", "gear_ratio: 0")),
                      kLineMotor3, "drivers.joints.motors[3].gear_ratio", "must be > 0");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineDefaults, "[-30, 30]", "[30, -30]")),
                      kLineDefaults, "drivers.joints.defaults.velocity_range_rad_s",
                      "min (30) must be below max (-30)");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineDefaults, "[-30, 30]", "[-30, 0, 30]")),
                      kLineDefaults, "drivers.joints.defaults.velocity_range_rad_s",
                      "expected [min, max]");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineDefaults, "{velocity", "{reply_length: 7, velocity")),
      kLineDefaults, "drivers.joints.defaults.reply_length", "must be 6 or 8");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineDefaults, "{velocity", "{effort: current, velocity")), kLineMotor0,
      "drivers.joints.motors[0].kt_nm_per_a", "missing required key");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineDefaults, "{velocity", "{kt_nm_per_a: 0.1, velocity")),
      kLineDefaults, "drivers.joints.defaults.kt_nm_per_a", "only used with effort: current");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineDefaults, "{velocity", "{motor_id: 3, velocity")),
                      kLineDefaults, "drivers.joints.defaults.motor_id", "unknown key 'motor_id'");
  EXPECT_CONFIG_ERROR(load_error(edit(kMit, kLineMotor0, "motor_id", "motorid")), kLineMotor0,
                      "drivers.joints.motors[0].motorid", "did you mean 'motor_id'");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kMit, kLineMotor0, "motor_id: 1}", "motor_id: 1, unwrap: 1}")), kLineMotor0,
      "drivers.joints.motors[0].unwrap", "expected true or false");
  const DriversConfig current =
      load_config_from_string(edit(kMit, kLineDefaults, "{velocity",
                                   "{effort: current, kt_nm_per_a: 0.091, motor_gear_ratio: 9, "
                                   "reply_length: 8, velocity"),
                              "current.yaml")
          .drivers;
  EXPECT_EQ(current.joints.mit[2].effort, MitEffort::kCurrent);
  EXPECT_EQ(current.joints.mit[2].kt_nm_per_a, 0.091);
  EXPECT_EQ(current.joints.mit[2].motor_gear_ratio, 9.0);
  EXPECT_EQ(current.joints.mit[2].reply_length, 8);
}

TEST(DriversSection, CanopenErrors) {
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoDefaults, "counts_per_rev: 4096, ", "")),
                      kLineCoMotor1 - 1, "drivers.joints.motors[0].counts_per_rev",
                      "missing required key");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoMotor1, "node_id: 2", "node_id: 128")),
                      kLineCoMotor1, "drivers.joints.motors[1].node_id", "in 1..127");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoMotor1, "node_id: 2", "node_id: 1")),
                      kLineCoMotor1, "drivers.joints.motors[1].node_id",
                      "CAN id 0x181 is already used on bus 'legs' by drivers.joints.motors[0]."
                      "node_id");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineCoObject1, "torque_actual", "position_actual")),
      kLineCoObject1, "drivers.joints.motors[3].tpdos[0].objects[1].object",
      "'position_actual' is already mapped at drivers.joints.motors[3].tpdos[0]."
      "objects[0].object");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoObject1, "offset: 4", "offset: 2")),
                      kLineCoObject1, "drivers.joints.motors[3].tpdos[0].objects[1].offset",
                      "overlaps drivers.joints.motors[3].tpdos[0].objects[0].offset (byte 2)");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoObject1, "offset: 4", "offset: 7")),
                      kLineCoObject1, "drivers.joints.motors[3].tpdos[0].objects[1].offset",
                      "ends past byte 8");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoObject1, "torque_actual", "statusword")),
                      kLineCoTpdos, "drivers.joints.motors[3].tpdos", "not mapped: torque_actual");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoTpdo1, "pdo: 4", "pdo: 1")), kLineCoTpdo1,
                      "drivers.joints.motors[3].tpdos[1].pdo", "TPDO1 is listed twice");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoTpdo1, "pdo: 4", "pdo: 5")), kLineCoTpdo1,
                      "drivers.joints.motors[3].tpdos[1].pdo", "in 1..4");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoObjectVel, "type: int16", "type: int64")),
                      kLineCoObjectVel, "drivers.joints.motors[3].tpdos[1].objects[0].type",
                      "must be one of 'int8'");
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoTpdo1 + 1, "cob_id: 0x3F0",
                                      "cob_id: 0x3F0\n            length: 1")),
                      kLineCoTpdo1 + 2, "drivers.joints.motors[3].tpdos[1].length", "need 2 bytes");
  // A COB-ID of another drive: 0x3F0 is free, 0x182 is motors[1]'s TPDO1.
  EXPECT_CONFIG_ERROR(load_error(edit(kCanopen, kLineCoTpdo1 + 1, "0x3F0", "0x182")),
                      kLineCoTpdo1 + 1, "drivers.joints.motors[3].tpdos[1].cob_id",
                      "CAN id 0x182 is already used on bus 'legs' by drivers.joints.motors[1]."
                      "node_id");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineCoTpdos, kCanopen.substr(kCanopen.find("        tpdos:")),
                      "        tpdos: []\n")),
      kLineCoTpdos, "drivers.joints.motors[3].tpdos", "1..4 TPDOs, got 0");
  EXPECT_CONFIG_ERROR(
      load_error(edit(kCanopen, kLineCoDefaults, "{counts", "{reply_length: 6, counts")),
      kLineCoDefaults, "drivers.joints.defaults.reply_length", "unknown key");
}

}  // namespace
}  // namespace legato::config
