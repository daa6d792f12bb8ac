#include "legato/sim/scenarios.hpp"

#include <cmath>
#include <numbers>

namespace legato::sim {
namespace {

/// Walk `distance` at `speed` (negative: backwards) then hold still for `pause_s`.
void walk(std::vector<MotionSegment>& plan, double distance, double speed, double pause_s) {
  // A segment of duration d at speed v covers exactly v d: the blends in and out of it shift
  // the motion by the same half blend time.
  plan.push_back({std::abs(distance / speed), speed, 0.0, 0.0});
  if (pause_s > 0.0) plan.push_back({pause_s, 0.0, 0.0, 0.0});
}

void turn(std::vector<MotionSegment>& plan, double angle, double rate, double pause_s) {
  plan.push_back({std::abs(angle / rate), 0.0, 0.0, angle > 0 ? rate : -rate});
  if (pause_s > 0.0) plan.push_back({pause_s, 0.0, 0.0, 0.0});
}

double plan_length(const std::vector<MotionSegment>& plan) {
  double t = 0.0;
  for (const auto& s : plan) t += s.duration_s;
  return t;
}

void set_trot(Scenario& s, double frequency_hz) {
  s.gait_name = "trot";
  s.gait = trot_gait();
  s.motion.gait_frequency_hz = frequency_hz;
  s.motion.height_amplitude = 0.01;
  s.motion.roll_amplitude = 0.01;
  s.motion.pitch_amplitude = 0.005;
}

void set_crawl(Scenario& s) {
  s.gait_name = "crawl";
  s.gait = crawl_gait();
  s.motion.gait_frequency_hz = 0.5;
  s.motion.height_amplitude = 0.005;
  s.motion.roll_amplitude = 0.01;
  s.motion.pitch_amplitude = 0.004;
  s.motion.sway_amplitude = 0.03;
}

/// A row of Table III (Experiment 2) with what the paper says of the run besides.
struct LogRow {
  const char* name;
  bool crawl;
  double duration_s;
  double length_m;  // of the 5 m wide area
  bool forward_and_back;
  double rpm;
  bool lamp;
  bool night;
};
constexpr LogRow kTableIII[] = {
    {"log1", true, 869, 20, true, 5, true, true},  // night, on-board LEDs (paper §VII-B-a)
    {"log2", true, 675, 20, false, 5, false, false},
    {"log3", false, 313, 20, true, 15, false, false},
    {"log4", false, 330, 20, true, 10, true, false},
    {"log5", false, 469, 7, true, 10, true, false},
};

/// Experiment 2: back and forth along the industrial area (or forward only), turning in place.
Scenario industrial_log(const LogRow& row, double height, double trot_speed) {
  const bool crawl = row.crawl, forward_and_back = row.forward_and_back;
  const double duration_s = row.duration_s;
  Scenario s;
  s.name = row.name;
  s.world = industrial_arena(row.length_m);
  if (row.night) s.world.lighting = {{0.0, 0.05}};
  if (!row.lamp) s.world.onboard_light = 0.0;
  s.duration_s = duration_s;
  s.lidar_rpm = row.rpm;
  if (crawl)
    set_crawl(s);
  else
    set_trot(s, 1.8);
  s.motion.start_position = Vec3(s.world.x_min + 1.0, 0.0, height);
  s.motion.stand_duration_s = 3.0;
  s.motion.ramp_duration_s = crawl ? 2.0 : 1.0;
  const double run_length = (s.world.x_max - 2.0) - s.motion.start_position.x();
  const double t_walk = duration_s - s.motion.stand_duration_s;
  std::vector<MotionSegment>& plan = s.motion.segments;
  if (!forward_and_back) {
    // One slow pass that takes the whole log.
    walk(plan, run_length, run_length / (t_walk - 5.0), 0.0);
  } else {
    const double speed = crawl ? 0.06 : trot_speed;
    double heading_sign = 1.0;
    while (plan_length(plan) < t_walk) {
      walk(plan, run_length, speed, 1.0);
      turn(plan, heading_sign * std::numbers::pi, 0.3, 1.0);  // turn in place (Fig. 3)
      heading_sign = -heading_sign;
    }
  }
  plan.push_back({60.0, 0.0, 0.0, 0.0});  // stand still after the plan
  s.description =
      s.name + ": " + s.gait_name + ", " + std::to_string(static_cast<int>(duration_s)) + " s, " +
      std::to_string(static_cast<int>(row.length_m)) + " x 5 m, " +
      (forward_and_back ? "F/B" : "F") + ", laser " + std::to_string(static_cast<int>(row.rpm)) +
      " RPM, ramp" + (s.world.rock_beds.empty() ? "" : " and rock bed") +
      (row.night ? ", night" : "") + (row.lamp ? ", on-board lamp" : "");
  return s;
}

}  // namespace

std::vector<std::string> scenario_names() {
  return {"exp1", "log1", "log2", "log3", "log4", "log5", "stand-walk"};
}

bool make_scenario(const std::string& name, double standing_height, double speed, Scenario& out) {
  const double trot_speed = speed > 0.0 ? speed : 0.4;
  if (name == "exp1") {
    Scenario s;
    s.name = name;
    s.world = lab_arena();
    set_trot(s, 1.6);
    s.duration_s = 29.0 * 60.0;
    s.lidar_rpm = 10.0;
    s.motion.start_position = Vec3(0.0, 0.0, standing_height);  // on the start line
    s.motion.stand_duration_s = 3.0;
    s.motion.ramp_duration_s = 1.0;
    // Forward to the target line and back to the start; the operator moves the target 10 cm
    // further every five cycles (1.5 m at first).
    const double v = speed > 0.0 ? speed : 0.3;
    for (int cycle = 0; plan_length(s.motion.segments) < s.duration_s; ++cycle) {
      const int moves = cycle / 5;  // the target moves every fifth cycle
      const double target = 1.5 + 0.1 * moves;
      walk(s.motion.segments, target, v, 2.0);
      walk(s.motion.segments, target, -v, 2.0);
    }
    s.description =
        "exp1: lab, trot forward to a target line and back (+10 cm every 5 cycles), "
        "29 min, ~400 m";
    out = s;
    return true;
  }
  for (const LogRow& row : kTableIII) {
    if (name == row.name) {
      out = industrial_log(row, standing_height, trot_speed);
      return true;
    }
  }
  if (name == "stand-walk") {
    Scenario s;
    s.name = name;
    s.world = lab_arena();
    s.world.target_lines_x.clear();
    set_trot(s, 1.6);
    s.duration_s = 3600.0;
    s.motion.start_position = Vec3(-2.0, 0.0, standing_height);
    s.motion.stand_duration_s = 3.0;
    s.motion.ramp_duration_s = 2.0;
    s.motion.forward_speed = speed > 0.0 ? speed : 0.4;
    s.description = "stand-walk: stand 3 s, then trot straight ahead on a flat floor";
    out = s;
    return true;
  }
  return false;
}

}  // namespace legato::sim
