// The front end and the tracker on synthetic images: a textured plane seen by a camera that
// moves sideways, so that the image shifts by a known sub-pixel amount; and refused input.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>
#include <random>

#include "legato/vo/feature_matcher.hpp"
#include "legato/vo/visual_odometry.hpp"

namespace legato::vo {
namespace {

constexpr double kDepth = 3.0;
const PinholeCamera kCam{512, 512, 290.0, 290.0, 255.5, 255.5};

cv::Mat texture(std::uint64_t seed) {
  cv::Mat noise(600, 600, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::normalize(noise, noise, 30, 220, cv::NORM_MINMAX);
  return noise;
}

/// The texture seen shifted by (dx, dy) px (bilinear), 512 x 512.
cv::Mat view(const cv::Mat& tex, double dx, double dy) {
  cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 40 + dx, 0, 1, 40 + dy);
  cv::Mat out;
  cv::warpAffine(tex, out, m, cv::Size(512, 512), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
  cv::Mat grey;
  out.convertTo(grey, CV_8U);
  return grey;
}

cv::Mat flat_depth() { return cv::Mat(512, 512, CV_32F, cv::Scalar(kDepth)); }

TEST(FeatureMatching, MatchesAShiftedImageToSubPixel) {
  const cv::Mat tex = texture(4);
  VoParams p;
  p.depth_noise_k = 0.0;
  FeatureDetector det(kCam, p);
  FrameFeatures a, b;
  det.detect(view(tex, 0, 0), flat_depth(), a);
  det.detect(view(tex, 3.3, -1.6), flat_depth(), b);  // content moves by (-3.3, +1.6)
  ASSERT_GT(a.features.size(), 200U);
  std::vector<FeatureMatch> m;
  match_features(a, b, kCam, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 24.0,
                 p.max_patch_sad, m);
  ASSERT_GT(m.size(), a.features.size() / 2);
  std::vector<double> ex, ey;
  for (const FeatureMatch& x : m) {
    const Eigen::Vector2d d = x.uv_cur - a.features[static_cast<std::size_t>(x.ref)].uv;
    ex.push_back(std::abs(d.x() + 3.3));
    ey.push_back(std::abs(d.y() - 1.6));
  }
  std::nth_element(ex.begin(), ex.begin() + static_cast<long>(ex.size() / 2), ex.end());
  std::nth_element(ey.begin(), ey.begin() + static_cast<long>(ey.size() / 2), ey.end());
  EXPECT_LT(ex[ex.size() / 2], 0.3);
  EXPECT_LT(ey[ey.size() / 2], 0.3);
}

/// Straight bright lines over a faint texture, 512 x 512: a horizontal and a vertical line that
/// cross, a slanted one, and a filled square whose four corners are corners.
cv::Mat lines_and_a_square() {
  cv::Mat faint;
  cv::normalize(texture(11), faint, 30, 50, cv::NORM_MINMAX);
  cv::Mat img;
  faint.convertTo(img, CV_8U);
  cv::line(img, cv::Point(30, 100), cv::Point(480, 100), cv::Scalar(200), 3);
  cv::line(img, cv::Point(60, 30), cv::Point(60, 480), cv::Scalar(200), 3);
  cv::line(img, cv::Point(100, 450), cv::Point(480, 400), cv::Scalar(200), 1);
  cv::rectangle(img, cv::Point(250, 170), cv::Point(330, 250), cv::Scalar(220), cv::FILLED);
  return img;
}

TEST(FeatureDetection, CornerEigenRatioTellsCornersFromEdges) {
  const cv::Mat img = lines_and_a_square();
  EXPECT_LT(corner_eigen_ratio(img, 250, 100), 0.02);  // on the horizontal line
  EXPECT_LT(corner_eigen_ratio(img, 60, 250), 0.02);   // on the vertical one
  EXPECT_GT(corner_eigen_ratio(img, 250, 170), 0.5);   // the square's corner
  EXPECT_GT(corner_eigen_ratio(img, 330, 250), 0.5);
  // A blurred random texture is a corner in every direction.
  cv::Mat tex;
  texture(7).convertTo(tex, CV_8U);
  EXPECT_GT(corner_eigen_ratio(tex, 300, 300), 0.2);
}

TEST(FeatureDetection, KeepsNoFeatureOnAStraightEdge) {
  // FAST fires along a slanted line (its pixel steps): a match there cannot be placed along the
  // line, and an edge along the image motion is then measured short. The line's ends and the
  // crossing of the other two are corners and stay.
  const cv::Mat img = lines_and_a_square();
  const Eigen::Vector2d a(100, 450), b(480, 400);
  const Eigen::Vector2d along = (b - a).normalized();
  int on_edge = 0, on_square = 0;
  for (const double min_ratio : {0.0, 0.1}) {
    VoParams p;
    p.min_corner_eigen_ratio = min_ratio;
    FeatureDetector det(kCam, p);
    FrameFeatures f;
    det.detect(img, flat_depth(), f);
    on_edge = 0;
    on_square = 0;
    for (const Feature& x : f.features) {
      const Eigen::Vector2d r = x.uv - a;
      const double s = r.dot(along);
      const double off = (r - s * along).norm();
      if (off < 6.0 && s > 16.0 && s < (b - a).norm() - 16.0) ++on_edge;
      if (x.uv.x() > 240 && x.uv.x() < 340 && x.uv.y() > 160 && x.uv.y() < 260) ++on_square;
    }
    if (min_ratio == 0.0) {
      EXPECT_GT(on_edge, 5) << "without the test FAST keeps the slanted line's steps";
    }
  }
  EXPECT_EQ(on_edge, 0);
  EXPECT_GE(on_square, 4);
}

TEST(FeatureDetection, ApertureShapeIsLongAlongAnEdgeOnly) {
  // A match on an edge slides along it: its pixel variance along the edge is 1 / ratio times
  // that across (at most kMaxApertureInflation), and a corner's stays round.
  const cv::Mat img = lines_and_a_square();
  // A smooth slanted line (3 px, anti-aliased: the 1 px one of lines_and_a_square is a row of
  // pixel steps, corners at its scale).
  cv::Mat smooth(480, 640, CV_8U, cv::Scalar(40));
  cv::line(smooth, cv::Point(100, 450), cv::Point(480, 400), cv::Scalar(200), 3, cv::LINE_AA);
  const Eigen::Vector2d along =
      (Eigen::Vector2d(480, 400) - Eigen::Vector2d(100, 450)).normalized();
  const Eigen::Matrix2d slanted = patch_structure_tensor(smooth, 290, 425);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(aperture_shape(slanted, 0.1));
  EXPECT_NEAR(es.eigenvalues()(0), 1.0, 1e-9);
  EXPECT_NEAR(es.eigenvalues()(1), std::min(kMaxApertureInflation, 1.0 / eigen_ratio(slanted)),
              1e-6);
  EXPECT_GT(es.eigenvalues()(1), 10.0);
  EXPECT_GT(std::abs(es.eigenvectors().col(1).dot(along)), 0.99);
  // The horizontal line is long along x, the vertical one along y.
  const Eigen::Matrix2d h = aperture_shape(patch_structure_tensor(img, 250, 100), 0.1);
  EXPECT_GT(h(0, 0), 10.0);
  EXPECT_NEAR(h(1, 1), 1.0, 0.01);
  const Eigen::Matrix2d v = aperture_shape(patch_structure_tensor(img, 60, 250), 0.1);
  EXPECT_NEAR(v(0, 0), 1.0, 0.01);
  EXPECT_GT(v(1, 1), 10.0);
  // The square's corner, a flat patch, and the shaping off: round.
  EXPECT_TRUE(aperture_shape(patch_structure_tensor(img, 250, 170), 0.1).isIdentity(0.0));
  EXPECT_TRUE(aperture_shape(Eigen::Matrix2d::Zero(), 0.1).isIdentity(0.0));
  EXPECT_TRUE(aperture_shape(slanted, 0.0).isIdentity(0.0));
  // The detector gives each feature its shape.
  VoParams p;
  p.aperture_eigen_ratio = 0.1;
  FeatureDetector det(kCam, p);
  FrameFeatures f;
  det.detect(img, flat_depth(), f);
  int long_ones = 0;
  for (const Feature& x : f.features) {
    const Eigen::Matrix2d t =
        patch_structure_tensor(f.pyramid[static_cast<std::size_t>(x.level)], x.x, x.y);
    EXPECT_TRUE(x.pixel_shape.isApprox(aperture_shape(t, 0.1)));
    if (x.pixel_shape.trace() > 3.0) ++long_ones;
  }
  EXPECT_GT(long_ones, 5);
}

TEST(VisualOdometry, TracksASidewaysMotion) {
  const cv::Mat tex = texture(9);
  VoParams p;
  p.depth_noise_k = 0.0;
  p.window_s = 0.15;
  VisualOdometry vo(kCam, CameraMounting{}, p);
  std::optional<VoMeasurement> m;
  EXPECT_EQ(vo.process(100'000'000, view(tex, 0, 0), flat_depth(), nullptr, m).outcome,
            FrameOutcome::kStarted);
  // Content moves left by 4 px: the camera moved right by 4 z / f.
  const FrameReport r = vo.process(200'000'000, view(tex, 4.0, 0.0), flat_depth(), nullptr, m);
  ASSERT_EQ(r.outcome, FrameOutcome::kTracked) << outcome_name(r.outcome);
  EXPECT_GT(r.inliers, 100);
  const double expected = 4.0 * kDepth / kCam.fx;
  EXPECT_NEAR(vo.odometry_pose().t.x(), expected, 0.01 * expected + 0.002);
  EXPECT_NEAR(vo.odometry_pose().t.y(), 0.0, 0.003);
  EXPECT_NEAR(vo.odometry_pose().t.z(), 0.0, 0.01);
  ASSERT_FALSE(m.has_value());  // 0.1 s < window
  const FrameReport r3 = vo.process(300'000'000, view(tex, 8.0, 0.0), flat_depth(), nullptr, m);
  ASSERT_EQ(r3.outcome, FrameOutcome::kTracked);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->t_start_ns, 100'000'000);
  EXPECT_EQ(m->t_end_ns, 300'000'000);
  EXPECT_NEAR(m->translation.x(), 2 * expected, 0.02 * expected + 0.003);
  EXPECT_EQ(vo.counters().measurements, 1U);
}

TEST(VisualOdometry, RefusesBadInputAndKeepsTracking) {
  const cv::Mat tex = texture(2);
  VisualOdometry vo(kCam, CameraMounting{}, VoParams{});
  std::optional<VoMeasurement> m;
  ASSERT_EQ(vo.process(1'000'000, view(tex, 0, 0), flat_depth(), nullptr, m).outcome,
            FrameOutcome::kStarted);
  const cv::Mat small(100, 100, CV_8U, cv::Scalar(100));
  EXPECT_EQ(vo.process(2'000'000, small, flat_depth(), nullptr, m).outcome,
            FrameOutcome::kBadInput);
  EXPECT_EQ(vo.process(3'000'000, view(tex, 1, 0), cv::Mat(), nullptr, m).outcome,
            FrameOutcome::kBadInput);
  cv::Mat depth16(512, 512, CV_16U, cv::Scalar(3000));
  EXPECT_EQ(vo.process(4'000'000, view(tex, 1, 0), depth16, nullptr, m).outcome,
            FrameOutcome::kBadInput);
  EXPECT_EQ(vo.process(1'000'000, view(tex, 1, 0), flat_depth(), nullptr, m).outcome,
            FrameOutcome::kBadInput);  // not after the key frame
  EXPECT_TRUE(vo.tracking());
  EXPECT_EQ(vo.process(5'000'000, view(tex, 1, 0), flat_depth(), nullptr, m).outcome,
            FrameOutcome::kTracked);
  EXPECT_EQ(vo.counters().outcomes[static_cast<std::size_t>(FrameOutcome::kBadInput)], 4U);
}

TEST(VisualOdometry, DarkAndDepthlessFramesFailAndReset) {
  const cv::Mat tex = texture(6);
  VisualOdometry vo(kCam, CameraMounting{}, VoParams{});
  std::optional<VoMeasurement> m;
  ASSERT_EQ(vo.process(1'000'000, view(tex, 0, 0), flat_depth(), nullptr, m).outcome,
            FrameOutcome::kStarted);
  cv::Mat dark;
  view(tex, 1, 0).convertTo(dark, CV_8U, 0.08);
  EXPECT_EQ(vo.process(2'000'000, dark, flat_depth(), nullptr, m).outcome, FrameOutcome::kDark);
  EXPECT_FALSE(vo.tracking());
  EXPECT_EQ(
      vo.process(3'000'000, view(tex, 1, 0), cv::Mat::zeros(512, 512, CV_32F), nullptr, m).outcome,
      FrameOutcome::kNoDepth);
  cv::Mat blurred;
  cv::GaussianBlur(view(tex, 1, 0), blurred, cv::Size(0, 0), 6.0);
  EXPECT_EQ(vo.process(4'000'000, blurred, flat_depth(), nullptr, m).outcome,
            FrameOutcome::kBlurred);
  EXPECT_EQ(vo.process(5'000'000, view(tex, 1, 0), flat_depth(), nullptr, m).outcome,
            FrameOutcome::kStarted);
  EXPECT_EQ(vo.counters().resets, 1U);
}

}  // namespace
}  // namespace legato::vo
