// OdometryTrack: a published track with a correction's jump in it. The odometry position
// follows the motion through the jump (the velocity integrated), the offset to the published
// position carries the jump, and a cloud moved by the offset at its end lands in the world of
// the published pose then.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "legato/aicp/odometry_track.hpp"

namespace legato::aicp {
namespace {

constexpr std::int64_t kStep = 5'000'000;  // the state stream's 200 Hz

TEST(OdometryTrack, IsContinuousThroughAJumpAndCarriesItInTheOffset) {
  OdometryTrack track;
  // 0.5 m/s along the base's x, the base yawed 90 deg (so along the world's y); at 1 s a
  // correction moves the published position by 10 cm in x.
  const Quat q(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  const Vec3 v_base(0.5, 0.0, 0.0);
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 0.005;
    Vec3 p(1.0, 2.0 + 0.5 * t, 0.3);
    if (k >= 200) p.x() += 0.10;
    track.push(k * kStep, q, p, v_base);
  }
  Mat3 R;
  Vec3 a, b;
  ASSERT_TRUE(track.odometry_at(199 * kStep, R, a));
  ASSERT_TRUE(track.odometry_at(201 * kStep, R, b));
  EXPECT_NEAR((b - a).norm(), 0.5 * 0.010, 1e-12);  // 1 cm of motion, no jump
  EXPECT_TRUE(R.isApprox(q.toRotationMatrix(), 1e-12));
  Vec3 before, after;
  ASSERT_TRUE(track.world_offset_at(100 * kStep, before));
  ASSERT_TRUE(track.world_offset_at(300 * kStep, after));
  EXPECT_NEAR((after - before - Vec3(0.10, 0.0, 0.0)).norm(), 0.0, 1e-9);
  // Interpolated between states.
  Vec3 mid;
  ASSERT_TRUE(track.odometry_at(100 * kStep + kStep / 2, R, mid));
  Vec3 p100, p101;
  ASSERT_TRUE(track.odometry_at(100 * kStep, R, p100));
  ASSERT_TRUE(track.odometry_at(101 * kStep, R, p101));
  EXPECT_NEAR((mid - 0.5 * (p100 + p101)).norm(), 0.0, 1e-12);

  // A wall point W seen at 0.5 s and at 1.5 s, its offset from the base d(t) as the LIDAR
  // measures it (the base moving by the odometry's motion). Placed with the published positions
  // the two land 10 cm apart (the jump); placed with the odometry ones they coincide, and moved
  // by the offset at the sweep's end they land on W in the published world after the jump.
  const Vec3 W(0.0, 10.0, 0.3);
  Reading r;
  std::vector<Vec3> published;
  for (std::int64_t t : {100 * kStep, 300 * kStep}) {
    Vec3 p, o;
    ASSERT_TRUE(track.odometry_at(t, R, p));
    ASSERT_TRUE(track.world_offset_at(t, o));
    const Vec3 d = R.transpose() * (W - p);
    const Vec3 placed = p + R * d;
    published.push_back(placed + o);
    r.points->push_back(pcl::PointXYZ(static_cast<float>(placed.x()),
                                      static_cast<float>(placed.y()),
                                      static_cast<float>(placed.z())));
  }
  EXPECT_NEAR((published[1] - published[0] - Vec3(0.10, 0.0, 0.0)).norm(), 0.0, 1e-9);
  Vec3 offset;
  ASSERT_TRUE(track.world_offset_at(400 * kStep, offset));
  ASSERT_TRUE(track.odometry_at(400 * kStep, r.R_w_b, r.p_w_b));
  translate(r, offset);
  EXPECT_NEAR((r.p_w_b - Vec3(1.10, 3.0, 0.3)).norm(), 0.0, 1e-9);  // the published pose at 2 s
  for (const pcl::PointXYZ& point : r.points->points)
    EXPECT_NEAR((point.getVector3fMap().cast<double>() - (W + Vec3(0.10, 0.0, 0.0))).norm(), 0.0,
                1e-5);

  // Not covered: before, after, across a gap; an older state is ignored.
  EXPECT_FALSE(track.odometry_at(-1, R, a));
  EXPECT_FALSE(track.odometry_at(401 * kStep, R, a));
  track.push(500 * kStep, q, Vec3(5.0, 5.0, 5.0), v_base);  // 0.5 s later: a gap
  EXPECT_FALSE(track.odometry_at(450 * kStep, R, a));
  ASSERT_TRUE(track.odometry_at(500 * kStep, R, a));
  EXPECT_NEAR((a - Vec3(5.0, 5.0, 5.0)).norm(), 0.0, 1e-12);  // restarted at the published one
  track.push(499 * kStep, q, Vec3::Zero(), v_base);
  EXPECT_EQ(track.latest_ns(), 500 * kStep);
}

}  // namespace
}  // namespace legato::aicp
