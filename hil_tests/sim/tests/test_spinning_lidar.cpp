// The Hokuyo UTM-30LX-EW on the Multisense SL's spindle (paper §III, §V-C): beam timing, the
// spinning scan plane, returns on the world's surfaces and the range noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "legato/sim/spinning_lidar.hpp"

namespace legato::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A base walking forward while turning and rocking: fast enough that a scan's 18.75 ms matter.
void walking_pose(double t, Mat3& R, Vec3& p) {
  R = rpy_to_matrix(0.05 * std::sin(9.0 * t), 0.04 * std::cos(7.0 * t), 0.3 * t);
  p = Vec3(1.0 + 0.5 * t, 0.1 * std::sin(t), 0.6 + 0.02 * std::sin(11.0 * t));
}

/// Is p on a face of box b, within tol?
bool on_box(const Box& b, const Vec3& p, double tol) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < b.min[a] - tol || p[a] > b.max[a] + tol) return false;
  for (int a = 0; a < 3; ++a)
    if (std::abs(p[a] - b.min[a]) < tol || std::abs(p[a] - b.max[a]) < tol) return true;
  return false;
}

TEST(SpinningLidar, BeamCountAndTiming) {
  const World w(industrial_arena());
  SpinningLidar lidar(SpinningLidarSpec{}, w);
  std::vector<double> times;
  const BasePoseAt pose = [&](double t, Mat3& R, Vec3& p) {
    times.push_back(t);
    walking_pose(t, R, p);
  };
  LidarScan scan;
  lidar.scan(2.0, 1'000'000'000'000, pose, scan);
  ASSERT_EQ(scan.ranges.size(), 1081U);
  ASSERT_EQ(times.size(), 1081U);
  // 40 Hz, 360 deg of mirror per scan, 270 deg of it measured: 18.75 ms over 1080 intervals.
  EXPECT_EQ(scan.beam_period_ns, 17361);
  EXPECT_NEAR(1080.0 * static_cast<double>(scan.beam_period_ns), 0.75 / 40.0 * 1e9, 1e3);
  EXPECT_EQ(scan.start_time_ns, 1'000'000'000'000 + 2'000'000'000);
  for (std::size_t i = 0; i < times.size(); ++i)
    EXPECT_NEAR(times[i], 2.0 + static_cast<double>(i) * 17361e-9, 1e-12);
  EXPECT_NEAR(scan.spindle_rate, 10.0 * 2.0 * kPi / 60.0, 1e-12);
  EXPECT_NEAR(scan.spindle_angle_start, 2.0 * scan.spindle_rate, 1e-12);
  // After a full turn of the spindle (6 s at 10 RPM) the start angle wraps to [0, 2 pi).
  lidar.scan(8.0, 0, pose, scan);
  EXPECT_NEAR(scan.spindle_angle_start, 2.0 * scan.spindle_rate, 1e-9);

  SpinningLidarSpec fast;
  fast.spindle_rpm = 15.0;
  SpinningLidar lidar15(fast, w);
  lidar15.scan(1.0, 0, pose, scan);
  EXPECT_NEAR(scan.spindle_rate, kPi / 2.0, 1e-12);
  EXPECT_NEAR(scan.spindle_angle_start, kPi / 2.0, 1e-12);
}

TEST(SpinningLidar, ScanPlaneContainsTheForwardSpindleAxis) {
  const World w(lab_arena());
  SpinningLidar lidar(SpinningLidarSpec{}, w);
  for (double a : {0.0, 0.4, kPi / 2.0, 2.5, 4.0}) {
    const Vec3 n(0.0, -std::sin(a), std::cos(a));  // normal of the scan plane: Rx(a) z
    for (int i = 0; i < 1081; ++i) {
      const Vec3 d = lidar.beam_direction_base(i, a);
      ASSERT_NEAR(d.norm(), 1.0, 1e-12);
      ASSERT_NEAR(d.dot(n), 0.0, 1e-12);
    }
    // The middle beam looks along the spindle axis; the ends 135 deg to either side of it.
    EXPECT_LT((lidar.beam_direction_base(540, a) - Vec3::UnitX()).norm(), 1e-12);
    EXPECT_NEAR(lidar.beam_direction_base(0, a).x(), std::cos(0.75 * kPi), 1e-12);
    EXPECT_NEAR(lidar.beam_direction_base(1080, a).x(), std::cos(0.75 * kPi), 1e-12);
  }
  // b = +90 deg (beam 900): left at a = 0 (horizontal plane), up at a = pi/2.
  EXPECT_LT((lidar.beam_direction_base(900, 0.0) - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_LT((lidar.beam_direction_base(900, kPi / 2.0) - Vec3::UnitZ()).norm(), 1e-12);
}

TEST(SpinningLidar, HalfASpindleRevolutionCoversAllButTheBlindSector) {
  const World w(industrial_arena());
  SpinningLidar lidar(SpinningLidarSpec{}, w);
  LidarScan scan;
  // 3 s at 10 RPM: half a revolution, 120 scans.
  std::vector<Vec3> dirs;
  const BasePoseAt still = [](double, Mat3& R, Vec3& p) {
    R.setIdentity();
    p = Vec3(1.0, 0.0, 0.6);
  };
  for (int k = 0; k < 120; ++k) {
    const double t = k / 40.0;
    lidar.scan(t, 0, still, scan);
    for (int i = 0; i < 1081; i += 2) {
      const double dt = i * static_cast<double>(scan.beam_period_ns) * 1e-9;
      dirs.push_back(
          lidar.beam_direction_base(i, scan.spindle_angle_start + scan.spindle_rate * dt));
    }
  }
  EXPECT_NEAR(120.0 / 40.0 * scan.spindle_rate, kPi, 1e-9);
  // Directions outside the backward blind cone (within 45 deg of -x) all have a beam nearby.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N;
  int tested = 0;
  double worst = 0.0;
  while (tested < 300) {
    const Vec3 q = Vec3(N(rng), N(rng), N(rng)).normalized();
    if (q.x() < -0.72) continue;
    ++tested;
    double best = -1.0;
    for (const Vec3& d : dirs) best = std::max(best, d.dot(q));
    worst = std::max(worst, std::acos(std::min(1.0, best)));
  }
  EXPECT_LT(worst, 2.0 * kPi / 180.0);
  bool left = false, right = false, up = false, down = false;
  for (const Vec3& d : dirs) {
    left = left || d.y() > 0.95;
    right = right || d.y() < -0.95;
    up = up || d.z() > 0.95;
    down = down || d.z() < -0.95;
  }
  EXPECT_TRUE(left && right && up && down);
}

TEST(SpinningLidar, NoiseFreeReturnsLieOnTheWorldsSurfaces) {
  const World w(industrial_arena());
  SpinningLidarSpec spec;
  spec.range_sigma = 0.0;
  SpinningLidar lidar(spec, w);
  const BasePoseAt pose = walking_pose;
  LidarScan scan;
  int returns = 0, beams = 0, raised_floor = 0, off_surface = 0;
  for (int k = 0; k < 120; k += 3) {
    const double t = k / 40.0;
    lidar.scan(t, 0, pose, scan);
    for (int i = 0; i < spec.beams; ++i) {
      ++beams;
      const float r = scan.ranges[static_cast<std::size_t>(i)];
      if (r == 0.0F) continue;
      ++returns;
      // The beam from the base's pose at its own time.
      const double dt = i * static_cast<double>(scan.beam_period_ns) * 1e-9;
      Mat3 R;
      Vec3 p;
      walking_pose(t + dt, R, p);
      const Vec3 o = p + R * spec.t_base_spindle;
      const Vec3 d =
          R * lidar.beam_direction_base(i, scan.spindle_angle_start + scan.spindle_rate * dt);
      const Vec3 q = o + static_cast<double>(r) * d;
      const double fh = w.floor_height(q.x(), q.y());
      bool on = std::abs(q.z() - fh) < 1e-3;
      if (on && fh > 0.01) ++raised_floor;
      for (const Box& b : w.spec().boxes) on = on || on_box(b, q, 1e-3);
      if (!on) ++off_surface;
    }
  }
  EXPECT_EQ(off_surface, 0);
  EXPECT_GT(returns, 95 * beams / 100);  // a closed arena: nearly every beam returns
  EXPECT_GT(raised_floor, 200);          // ramps and the rock bed are in the cloud
}

TEST(SpinningLidar, RangeNoiseAndDeterminism) {
  const World w(industrial_arena());
  SpinningLidarSpec clean_spec;
  clean_spec.range_sigma = 0.0;
  SpinningLidarSpec other;
  other.seed = 6;
  SpinningLidar noisy(SpinningLidarSpec{}, w), twin(SpinningLidarSpec{}, w), reseeded(other, w),
      clean(clean_spec, w);
  const BasePoseAt pose = walking_pose;
  LidarScan a, b, c, z;
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < 6; ++k) {
    const double t = 0.5 + k / 40.0;
    noisy.scan(t, 0, pose, a);
    twin.scan(t, 0, pose, b);
    reseeded.scan(t, 0, pose, c);
    clean.scan(t, 0, pose, z);
    EXPECT_EQ(a.ranges, b.ranges);
    EXPECT_NE(a.ranges, c.ranges);
    for (std::size_t i = 0; i < a.ranges.size(); ++i) {
      if (a.ranges[i] == 0.0F || z.ranges[i] == 0.0F) continue;
      const double e = static_cast<double>(a.ranges[i]) - static_cast<double>(z.ranges[i]);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  ASSERT_GT(n, 6000);
  const double m = sum / n;
  EXPECT_NEAR(std::sqrt(sum2 / n - m * m), 0.01, 0.001);
  EXPECT_LT(std::abs(m), 1e-3);
}

}  // namespace
}  // namespace legato::sim
