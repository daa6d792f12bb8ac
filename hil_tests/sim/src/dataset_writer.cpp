#include "legato/sim/dataset_writer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "dataset_files.hpp"
#include "legato/sim/camera_rig.hpp"
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/spinning_lidar.hpp"
#include "legato/sim/world.hpp"

namespace legato::sim {
namespace {

using Clock = std::chrono::steady_clock;
using files::File;
using files::write_pgm16_mm;
using files::write_pgm8;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

DatasetSummary record_dataset(const RobotModel& model,
                              const std::array<LegJointVec, kMaxLegs>& nominal_q,
                              const Scenario& scenario, const DatasetOptions& o,
                              const std::string& dir) {
  const auto wall0 = Clock::now();
  DatasetSummary sum;
  const World world(scenario.world);
  SimulatorSpec s;
  s.motion = scenario.motion;
  s.motion.world = &world;
  s.gait = scenario.gait;
  if (!imu_profile_by_name(o.imu, s.imu))
    throw std::runtime_error("record_dataset: unknown IMU profile " + o.imu);
  s.joints = hyq_joint_sensors();
  s.seed = o.seed;
  s.errors = o.errors;
  if (!o.vibration) s.vibration = ImpactVibration::none();
  if (!(o.camera_rate_hz > 0.0 && o.camera_rate_hz <= 100.0))
    throw std::runtime_error("record_dataset: camera rate must be in (0, 100] Hz");
  RobotSimulator sim(model, nominal_q, s);
  const double duration = o.duration_s > 0.0 ? o.duration_s : scenario.duration_s;
  const long n = std::lround(duration * s.rate_hz);

  std::filesystem::create_directories(dir);
  StereoCameraSpec cam_spec =
      camera_spec_for_size(o.camera_width, o.camera_height, o.camera_rate_hz);
  cam_spec.seed = o.seed ^ 0x63616dULL;
  SpinningLidarSpec lidar_spec;
  lidar_spec.spindle_rpm = scenario.lidar_rpm;
  lidar_spec.seed = o.seed ^ 0x6c6964ULL;
  StereoCamera camera(cam_spec, world);
  SpinningLidar lidar(lidar_spec, world);

  {
    File meta(dir + "/dataset.yaml", "w");
    std::FILE* f = meta.get();
    std::fprintf(f, "# legato dataset (docs/dataset.md)\nformat_version: 2\n");
    std::fprintf(f, "scenario: %s\ndescription: \"%s\"\nworld: %s\n", scenario.name.c_str(),
                 scenario.description.c_str(), scenario.world.name.c_str());
    const Vec3& m = o.errors.imu_mount_rpy;
    std::fprintf(f,
                 "# imu.csv is in the true IMU frame: the config's mounting rotated by this\n"
                 "# roll, pitch, yaw (the simulated alignment residual, rad)\n"
                 "imu_mount_error_rpy: [%.6f, %.6f, %.6f]\n",
                 m.x(), m.y(), m.z());
    std::fprintf(f, "seed: %llu\nimu_profile: %s\nduration_s: %.3f\n",
                 static_cast<unsigned long long>(o.seed), o.imu.c_str(), duration);
    // The simulated IMU's white-noise densities (its data sheet), as a config's imu_noise takes
    // them (legato-sim run tells the filter these).
    std::fprintf(f, "imu_noise: {gyro_noise_density: %.17g, accel_noise_density: %.17g}\n",
                 s.imu.gyro_noise_density, s.imu.accel_noise_density);
    std::fprintf(f, "start_time_ns: %lld\nimu_rate_hz: %.1f\njoint_rate_hz: %.1f\n",
                 static_cast<long long>(s.start_time_ns), s.rate_hz, s.rate_hz);
    std::fprintf(f, "legs: [");
    for (int l = 0; l < model.num_legs; ++l)
      std::fprintf(f, "%s%s", l ? ", " : "",
                   std::string(model.legs[static_cast<std::size_t>(l)].name_view()).c_str());
    std::fprintf(f, "]\n");
    if (o.camera) files::write_camera_yaml(f, cam_spec);
    if (o.lidar) files::write_lidar_yaml(f, lidar_spec);
    meta.close();
  }

  File imu_f(dir + "/imu.csv", "w"), joints_f(dir + "/joints.csv", "w");
  File gt_f(dir + "/ground_truth.csv", "w"), tum_f(dir + "/ground_truth.tum", "w");
  std::fprintf(imu_f.get(), "time_ns,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n");
  std::fprintf(joints_f.get(), "time_ns");
  for (int l = 0; l < model.num_legs; ++l) {
    const LegModel& leg = model.legs[static_cast<std::size_t>(l)];
    for (int j = 0; j < leg.num_joints; ++j)
      for (const char* q : {"q", "qd", "tau"})
        std::fprintf(joints_f.get(), ",%s_%d_%s", std::string(leg.name_view()).c_str(), j, q);
  }
  std::fprintf(joints_f.get(), "\n");
  std::fprintf(gt_f.get(), "time_ns,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz");
  for (int l = 0; l < model.num_legs; ++l)
    std::fprintf(gt_f.get(), ",stance_%s",
                 std::string(model.legs[static_cast<std::size_t>(l)].name_view()).c_str());
  std::fprintf(gt_f.get(), "\n");
  std::fprintf(tum_f.get(), "# timestamp tx ty tz qx qy qz qw\n");

  std::unique_ptr<File> frames_f, scans_f, ranges_f;
  if (o.camera) {
    std::filesystem::create_directories(dir + "/camera/grey");
    std::filesystem::create_directories(dir + "/camera/depth");
    frames_f = std::make_unique<File>(dir + "/camera/frames.csv", "w");
    std::fprintf(frames_f->get(), "%s", files::kFramesCsvHeader);
  }
  if (o.lidar) {
    std::filesystem::create_directories(dir + "/lidar");
    scans_f = std::make_unique<File>(dir + "/lidar/scans.csv", "w");
    ranges_f = std::make_unique<File>(dir + "/lidar/ranges.f32", "wb");
    std::fputs(files::kScansCsvHeader, scans_f->get());
  }
  const BaseMotion& motion = sim.motion();
  const BasePoseAt pose_at = [&motion](double t, Mat3& R, Vec3& p) {
    const BasePose bp = motion.pose(t);
    R = bp.rotation;
    p = bp.position;
  };
  CameraFrame frame;
  LidarScan scan;
  std::vector<std::uint8_t> scratch;
  // Frame i is captured at the tick nearest to i / rate: the rate holds on average whether or
  // not it divides 1 kHz.
  auto camera_tick = [&](long i) {
    return std::lround(static_cast<double>(i) * s.rate_hz / o.camera_rate_hz);
  };
  const long lidar_every = std::lround(s.rate_hz / lidar_spec.scan_rate_hz);
  const std::string grey_dir = dir + "/camera/grey/", depth_dir = dir + "/camera/depth/";
  for (long k = 0; k < n; ++k) {
    const SimSample& smp = sim.step();
    const double t = static_cast<double>(k) / s.rate_hz;
    const ImuSample& imu = smp.imu;
    // Every value as the shortest text that reads back to the same double (files::write_exact).
    std::fprintf(imu_f.get(), "%lld", static_cast<long long>(imu.time_ns));
    for (int a = 0; a < 3; ++a) files::write_exact(imu_f.get(), imu.angular_rate[a]);
    for (int a = 0; a < 3; ++a) files::write_exact(imu_f.get(), imu.specific_force[a]);
    std::fputc('\n', imu_f.get());
    std::fprintf(joints_f.get(), "%lld", static_cast<long long>(smp.joints.time_ns));
    for (int l = 0; l < model.num_legs; ++l) {
      const LegJointSample& js = smp.joints.legs[static_cast<std::size_t>(l)];
      for (int j = 0; j < model.legs[static_cast<std::size_t>(l)].num_joints; ++j) {
        files::write_exact(joints_f.get(), js.position[j]);
        files::write_exact(joints_f.get(), js.velocity[j]);
        files::write_exact(joints_f.get(), js.torque[j]);
      }
    }
    std::fputc('\n', joints_f.get());
    const GroundTruth& gt = smp.truth;
    std::fprintf(gt_f.get(), "%lld", static_cast<long long>(gt.time_ns));
    for (int a = 0; a < 3; ++a) files::write_exact(gt_f.get(), gt.position[a]);
    for (const double c :
         {gt.orientation.w(), gt.orientation.x(), gt.orientation.y(), gt.orientation.z()})
      files::write_exact(gt_f.get(), c);
    for (int a = 0; a < 3; ++a) files::write_exact(gt_f.get(), gt.velocity_base[a]);
    for (int a = 0; a < 3; ++a) files::write_exact(gt_f.get(), gt.angular_velocity_base[a]);
    for (int l = 0; l < model.num_legs; ++l)
      std::fprintf(gt_f.get(), ",%d", gt.stance[static_cast<std::size_t>(l)] ? 1 : 0);
    std::fprintf(gt_f.get(), "\n");
    if (k % 10 == 0) {
      std::fprintf(tum_f.get(), "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n",
                   static_cast<double>(gt.time_ns) * 1e-9, gt.position.x(), gt.position.y(),
                   gt.position.z(), gt.orientation.x(), gt.orientation.y(), gt.orientation.z(),
                   gt.orientation.w());
    }
    ++sum.imu_samples;
    if (o.camera && k == camera_tick(sum.camera_frames)) {
      const auto r0 = Clock::now();
      render_at_sample(camera, sim, model, gt, t, frame);
      const std::string name = files::frame_file_name(sum.camera_frames);
      write_pgm8(grey_dir + name, frame.width, frame.height, frame.grey);
      write_pgm16_mm(depth_dir + name, frame.width, frame.height, frame.depth, scratch);
      files::write_frame_row(frames_f->get(), sum.camera_frames, frame.capture_time_ns,
                             frame.arrival_time_ns, frame.ambient, frame.blur_px);
      ++sum.camera_frames;
      sum.render_s += seconds_since(r0);
    }
    if (o.lidar && k % lidar_every == 0) {
      const auto r0 = Clock::now();
      lidar.scan(t, s.start_time_ns, pose_at, scan);
      files::write_lidar_ranges(ranges_f->get(), scan.ranges);
      files::write_scan_row(scans_f->get(), sum.lidar_scans, scan);
      ++sum.lidar_scans;
      sum.lidar_s += seconds_since(r0);
    }
  }
  imu_f.close();
  joints_f.close();
  gt_f.close();
  tum_f.close();
  if (frames_f) frames_f->close();
  if (scans_f) scans_f->close();
  if (ranges_f) ranges_f->close();
  sum.wall_s = seconds_since(wall0);
  return sum;
}

}  // namespace legato::sim
