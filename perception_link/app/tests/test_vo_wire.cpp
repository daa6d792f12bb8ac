// A VO window becomes a VO message the link's gate accepts, with its times shifted and its
// covariance laid out as the wire's upper triangle.
#include <gtest/gtest.h>

#include "legato/perception/vo_wire.hpp"
#include "legato/wire/codec.hpp"

namespace legato::perception {
namespace {

TEST(VoWire, WindowBecomesAValidMessage) {
  vo::VoMeasurement m;
  m.t_start_ns = 1'000'000'000;
  m.t_end_ns = 3'500'000'000;
  m.translation = Eigen::Vector3d(0.7, -0.02, 0.01);
  m.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Random();
  m.covariance = 1e-4 * (a * a.transpose() + Eigen::Matrix<double, 6, 6>::Identity());
  m.inliers = 240;
  m.reprojection_px = 0.6;
  m.keyframe_changed = true;
  const wire::VoMotion w = to_vo_motion(m, 77, 5'000'000'000);
  EXPECT_EQ(w.t_start_ns, 6'000'000'000);
  EXPECT_EQ(w.t_end_ns, 8'500'000'000);
  EXPECT_EQ(w.correction_id, 77U);
  EXPECT_EQ(w.inliers, 240U);
  EXPECT_EQ(w.status, wire::kVoKeyFrameChanged);
  EXPECT_DOUBLE_EQ(w.translation[0], 0.7);
  EXPECT_NEAR(w.rotation[0], std::cos(0.05), 1e-12);
  EXPECT_NEAR(w.rotation[3], std::sin(0.05), 1e-12);
  EXPECT_DOUBLE_EQ(w.covariance[static_cast<std::size_t>(wire::covariance_index(1, 4))],
                   m.covariance(1, 4));
  EXPECT_DOUBLE_EQ(w.covariance[static_cast<std::size_t>(wire::covariance_index(5, 5))],
                   m.covariance(5, 5));
  EXPECT_EQ(wire::validate(wire::Message{w}), wire::DecodeError::kNone);
}

TEST(VoWire, FirstCorrectionIdGrowsWithTheWallClock) {
  // Seconds since 1970: far above any id a previous run of a few hours could have reached
  // from its own start, and non-decreasing.
  const std::uint32_t a = first_correction_id();
  EXPECT_GT(a, 1'700'000'000U);
  EXPECT_GE(first_correction_id(), a);
}

}  // namespace
}  // namespace legato::perception
