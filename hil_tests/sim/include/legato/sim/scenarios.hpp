#pragma once
// The runs of the paper's experiments (§VII), deterministic from the seed:
//   exp1        the lab of Experiment 1: trot forward to a target line and back to the start,
//               the target moved 10 cm further every five cycles; 29 min, about 400 m.
//   log1..log5  Experiment 2 in the industrial area (Table III): gait, duration, area, laser spin
//               rate and the ramp; forward-and-back runs turn in place at each end.
//   stand-walk  stand, then trot straight ahead at constant speed on a flat floor (the
//               foundation's scenario; quick checks).
#include <string>
#include <vector>

#include "legato/sim/base_motion.hpp"
#include "legato/sim/trot_gait.hpp"
#include "legato/sim/world.hpp"

namespace legato::sim {

struct Scenario {
  std::string name;
  std::string description;  // one line, for reports
  std::string gait_name;    // "trot" or "crawl"
  WorldSpec world;
  BaseMotionSpec motion;  // motion.world is left null: point it at the World built from `world`
  GaitSpec gait;
  double duration_s = 0.0;  // full length of the run
  double lidar_rpm = 10.0;  // the robot's lamp is world.onboard_light (0: off)
};

/// Names of all scenarios, in the paper's order.
std::vector<std::string> scenario_names();
/// Builds the named scenario for a robot whose base stands `standing_height` above the floor.
/// `speed` (m/s, > 0) replaces the scenario's walking speed where it has one (stand-walk, trot).
/// Returns false for an unknown name.
bool make_scenario(const std::string& name, double standing_height, double speed, Scenario& out);

}  // namespace legato::sim
