// A robot team's own estimator loop on a recorded log, against the installed legato package: the
// robot config, the dataset's samples as the firmware assembles them, the Estimator ticked by
// every IMU sample, and the published state written as TUM. Its output is legato-estimate's
// estimate.tum, byte for byte (offline/tests/test_consumer.sh).
#include <cstdio>
#include <exception>

#include "legato/config/robot_config.hpp"
#include "legato/estimator/estimator.hpp"
#include "legato/eval/ddt.hpp"
#include "legato/offline/dataset.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: my_estimator ROBOT.yaml DATASET OUT.tum\n");
    return 1;
  }
  try {
    const legato::config::RobotConfig robot = legato::config::load_robot_config(argv[1]);
    const legato::offline::DatasetInfo info = legato::offline::read_dataset_info(argv[2]);
    legato::offline::RefusalLog refusals;
    legato::offline::SampleAssembly samples(robot, info, {}, refusals);
    legato::Estimator estimator(robot.robot, robot.estimator);
    legato::eval::TumWriter tum(argv[3]);
    legato::ImuSample imu;
    legato::JointSample joints;
    long ticks = 0;
    while (samples.next(imu, joints)) {
      estimator.tick(imu, joints, [&](const legato::BaseStateEstimate& e) {
        if (e.status == legato::EstimatorStatus::kRunning)
          tum.write(e.time_ns, e.position, e.orientation);
      });
      ++ticks;
    }
    tum.close();
    const legato::EstimatorCounters& c = estimator.counters();
    std::printf("my_estimator: %ld ticks, %llu leg-odometry updates, %ld rows refused\n", ticks,
                static_cast<unsigned long long>(c.lo_updates), refusals.total_rows());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "my_estimator: %s\n", e.what());
    return 2;
  }
  return 0;
}
