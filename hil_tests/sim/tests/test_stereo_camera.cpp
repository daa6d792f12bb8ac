// The simulated Multisense SL camera (paper §III) against closed-form geometry: depth of the floor
// plane, the SGM noise sigma_z = k z^2, determinism, motion blur, the lighting and the auto
// exposure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <vector>

#include "legato/sim/stereo_camera.hpp"

namespace legato::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A 128 x 128 camera with the full-size camera's field of view.
StereoCameraSpec small_spec() {
  StereoCameraSpec s;
  s.width = s.height = 128;
  s.fx = s.fy = 580.0 / 8.0;
  s.cx = s.cy = 63.5;
  return s;
}

/// Rotation world <- optical frame of a camera heading `yaw`, pitched `pitch` down, no roll.
Mat3 look(double yaw, double pitch) {
  const Vec3 z(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch));
  const Vec3 x(std::sin(yaw), -std::cos(yaw), 0.0);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

/// Depth of pixel (u, v) on the plane z = 0 in closed form, or 0 when the floor point is not in
/// the lab's clear middle (no walls or furniture in front of it or on the way to it).
double lab_floor_depth(const StereoCameraSpec& s, const Mat3& R, const Vec3& p, int u, int v) {
  const Vec3 r = R * Vec3((u - s.cx) / s.fx, (v - s.cy) / s.fy, 1.0);  // optical z = 1
  if (r.z() >= 0.0) return 0.0;
  const double z = -p.z() / r.z();
  const Vec3 q = p + z * r;
  if (q.x() < -2.5 || q.x() > 5.5 || std::abs(q.y()) > 2.0) return 0.0;
  return z;
}

double mean(const std::vector<std::uint8_t>& img) {
  double s = 0.0;
  for (std::uint8_t g : img) s += g;
  return s / static_cast<double>(img.size());
}

TEST(StereoCamera, SpecLooksAheadPitched15DegDown) {
  const StereoCameraSpec s;
  const Mat3& R = s.R_base_cam;
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  const double p = 15.0 * kPi / 180.0;
  EXPECT_LT((R * Vec3::UnitZ() - Vec3(std::cos(p), 0, -std::sin(p))).norm(), 1e-12);  // ahead
  EXPECT_LT((R * Vec3::UnitX() - Vec3(0, -1, 0)).norm(), 1e-12);  // image right = base right
  EXPECT_LT(R(2, 1), -0.9);                                       // image down: mostly down
}

TEST(StereoCamera, DepthOfTheFloorMatchesThePlane) {
  const World lab(lab_arena());
  StereoCameraSpec s = small_spec();
  s.depth_noise_k = 0.0;
  s.read_noise = 0.0;
  s.sgm_min_contrast = 0.0;  // geometry only: depth on every pixel
  StereoCamera cam(s, lab);
  const Mat3 R = look(0.15, 50.0 * kPi / 180.0);
  const Vec3 p(0.2, -0.1, 1.2);
  CameraFrame f;
  cam.render(R, p, Vec3::Zero(), 0.0, f);
  ASSERT_EQ(f.width, 128);
  ASSERT_EQ(f.depth.size(), 128U * 128U);
  int checked = 0;
  for (int v = 0; v < s.height; ++v) {
    for (int u = 0; u < s.width; ++u) {
      const double truth = lab_floor_depth(s, R, p, u, v);
      if (truth <= 0.0 || truth > s.max_depth) continue;
      ++checked;
      const double d = f.depth[static_cast<std::size_t>(v * s.width + u)];
      ASSERT_NEAR(d, truth, 1e-3 * truth) << u << "," << v;
    }
  }
  EXPECT_GT(checked, 12000);
  // The nearest floor is beyond min_depth here; walls far away still have depth (< 15 m).
  EXPECT_GT(f.depth[0], 0.0F);
}

TEST(StereoCamera, DepthNoiseGrowsWithTheSquareOfDepth) {
  const World lab(lab_arena());
  StereoCameraSpec s = small_spec();  // default k = 0.0064
  s.sgm_min_contrast = 0.0;           // depth on every pixel
  StereoCamera cam(s, lab);
  const Mat3 R = look(0.0, 35.0 * kPi / 180.0);
  const Vec3 p(-1.0, 0.0, 1.0);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  CameraFrame f;
  for (int frame = 0; frame < 2; ++frame) {
    cam.render(R, p, Vec3::Zero(), 0.1 * frame, f);
    for (int v = 0; v < s.height; ++v) {
      for (int u = 0; u < s.width; ++u) {
        const double truth = lab_floor_depth(s, R, p, u, v);
        if (truth <= 0.0) continue;
        const double d = f.depth[static_cast<std::size_t>(v * s.width + u)];
        ASSERT_GT(d, 0.0);
        const double e = (d - truth) / (truth * truth);
        sum += e;
        sum2 += e * e;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 15000);
  const double m = sum / n, sd = std::sqrt(sum2 / n - m * m);
  EXPECT_NEAR(sd, 0.0064, 0.15 * 0.0064);
  EXPECT_LT(std::abs(m), 5e-4);
}

TEST(StereoCamera, SameSeedSameFramesOtherSeedOtherFrames) {
  const World w(industrial_arena());
  const StereoCameraSpec s = small_spec();
  StereoCameraSpec s2 = s;
  s2.seed = s.seed + 1;
  StereoCamera a(s, w), b(s, w), c(s2, w);
  const Mat3 R = look(0.05, 0.3);
  const Vec3 p(1.0, 0.2, 0.8), omega(0.3, -0.8, 0.2);
  CameraFrame fa, fb, fc;
  for (int k = 0; k < 3; ++k) {
    const double t = 0.1 * k;
    a.render(R, p, omega, t, fa);
    b.render(R, p, omega, t, fb);
    c.render(R, p, omega, t, fc);
    EXPECT_EQ(fa.grey, fb.grey);
    EXPECT_EQ(fa.depth, fb.depth);
    EXPECT_NE(fa.grey, fc.grey);
    EXPECT_NE(fa.depth, fc.depth);
  }
}

TEST(StereoCamera, FrameTimesAndNoReallocation) {
  const World lab(lab_arena());
  StereoCamera cam(small_spec(), lab);
  CameraFrame f;
  cam.render(look(0, 0.3), Vec3(0, 0, 1), Vec3::Zero(), 1.5, f);
  EXPECT_EQ(f.capture_time_ns, 1'500'000'000);
  EXPECT_EQ(f.arrival_time_ns, 1'625'000'000);
  const std::uint8_t* grey = f.grey.data();
  const float* depth = f.depth.data();
  cam.render(look(0.5, 0.2), Vec3(1, 0, 1), Vec3(0, 1, 0), 1.6, f);
  EXPECT_EQ(f.grey.data(), grey);
  EXPECT_EQ(f.depth.data(), depth);
  EXPECT_EQ(f.capture_time_ns, 1'600'000'000);
}

/// Pixel motion of the image corners for a rotation by angle*axis (optical frame) about
/// mid-exposure, by projecting the corners' rays before and after: the largest of them.
double corner_motion(const StereoCameraSpec& s, const Vec3& omega) {
  const double T = s.exposure_s;
  const Mat3 half =
      Eigen::AngleAxisd(0.5 * T * omega.norm(), omega.normalized()).toRotationMatrix();
  double best = 0.0;
  for (int u : {0, s.width - 1}) {
    for (int v : {0, s.height - 1}) {
      const Vec3 r((u - s.cx) / s.fx, (v - s.cy) / s.fy, 1.0);
      // A fixed direction seen from a camera turned by -+half: R^T r.
      const Vec3 a = half * r, b = half.transpose() * r;
      const double du = s.fx * (a.x() / a.z() - b.x() / b.z());
      const double dv = s.fy * (a.y() / a.z() - b.y() / b.z());
      best = std::max(best, std::hypot(du, dv));
    }
  }
  return best;
}

TEST(StereoCamera, MotionBlurOfAYawRate) {
  const World lab(lab_arena());
  const Mat3 R = look(0.0, 0.0);  // level, looking along x: world up is optical -y
  const double rate = 2.0;        // rad/s
  const Vec3 omega_cam = R.transpose() * Vec3(0, 0, rate);
  CameraFrame f;
  {
    // A narrow field of view: the image motion is the same everywhere, |w| T f.
    StereoCameraSpec s = small_spec();
    s.fx = s.fy = 1000.0;
    StereoCamera cam(s, lab);
    cam.render(R, Vec3(0, 0, 1), omega_cam, 0.0, f);
    EXPECT_NEAR(f.blur_px, rate * s.exposure_s * s.fx, 0.05 * rate * s.exposure_s * s.fx);
  }
  {
    // The full field of view: the corners move most (1 + x^2 and the x y term).
    const StereoCameraSpec s = small_spec();
    StereoCamera cam(s, lab);
    cam.render(R, Vec3(0, 0, 1), omega_cam, 0.0, f);
    const double expected = corner_motion(s, omega_cam);
    EXPECT_GT(expected, 1.5 * rate * s.exposure_s * s.fx);
    EXPECT_NEAR(f.blur_px, expected, 0.02 * expected);
    cam.render(R, Vec3(0, 0, 1), Vec3::Zero(), 0.0, f);
    EXPECT_EQ(f.blur_px, 0.0);
    const Vec3 roll_pitch(0.7, 0.0, -1.1);
    cam.render(R, Vec3(0, 0, 1), roll_pitch, 0.0, f);
    EXPECT_NEAR(f.blur_px, corner_motion(s, roll_pitch), 0.02 * corner_motion(s, roll_pitch));
  }
}

TEST(StereoCamera, MotionBlurSmoothsTheImageAlongTheFlow) {
  const World lab(lab_arena());
  StereoCameraSpec s = small_spec();
  s.read_noise = 0.0;
  StereoCamera cam(s, lab);
  const Mat3 R = look(0.0, 0.6);  // the lab floor and its target lines
  const Vec3 p(0.5, 0.0, 1.0);
  // Energy of the horizontal differences of the image.
  auto energy = [&](const CameraFrame& f) {
    double e = 0.0;
    for (int v = 0; v < f.height; ++v)
      for (int u = 1; u < f.width; ++u) {
        const double d = f.grey[static_cast<std::size_t>(v * f.width + u)] -
                         f.grey[static_cast<std::size_t>(v * f.width + u - 1)];
        e += d * d;
      }
    return e;
  };
  CameraFrame sharp, blurred;
  cam.render(R, p, Vec3::Zero(), 0.0, sharp);
  cam.render(R, p, Vec3(0, 4.0, 0), 0.0, blurred);  // yaw in the image: horizontal flow
  EXPECT_GT(blurred.blur_px, 4.0);
  EXPECT_LT(energy(blurred), 0.6 * energy(sharp));
  // Blur moves light around but keeps it: the mean level stays.
  EXPECT_NEAR(mean(blurred.grey), mean(sharp.grey), 0.03 * mean(sharp.grey));
}

TEST(StereoCamera, DarkPhaseImagesAreDarker) {
  WorldSpec spec = industrial_arena();
  const World w(spec);
  spec.onboard_light = 0.0;
  const World no_lamp(spec);
  const StereoCameraSpec s = small_spec();
  StereoCamera cam(s, w), cam_no_lamp(s, no_lamp);
  // The camera on the base at the start of the run, standing 0.6 m high.
  const Mat3 R = s.R_base_cam;
  const Vec3 p = Vec3(0, 0, 0.6) + s.t_base_cam;
  CameraFrame bright, dark, darker;
  cam.render(R, p, Vec3::Zero(), 10.0, bright);
  cam.render(R, p, Vec3::Zero(), 400.0, dark);
  cam_no_lamp.render(R, p, Vec3::Zero(), 400.0, darker);
  EXPECT_DOUBLE_EQ(bright.ambient, 1.0);
  EXPECT_LE(dark.ambient, 0.1);
  EXPECT_GT(mean(bright.grey), 60.0);
  EXPECT_LT(mean(dark.grey), 0.5 * mean(bright.grey));
  EXPECT_LT(mean(darker.grey), 0.8 * mean(dark.grey));  // the lamp helps in the dark
  // SGM needs texture above the noise: the feature-less concrete keeps its depth in bright light
  // and loses it in the dark; the lamp gives some of it back.
  auto valid = [](const CameraFrame& f) {
    return std::count_if(f.depth.begin(), f.depth.end(), [](float d) { return d > 0.0F; });
  };
  std::printf("pixels with depth: bright %ld, dark with lamp %ld, dark without %ld of %zu\n",
              static_cast<long>(valid(bright)), static_cast<long>(valid(dark)),
              static_cast<long>(valid(darker)), bright.depth.size());
  EXPECT_GT(valid(bright), 8000);
  EXPECT_LT(valid(darker), valid(bright) / 2);
  EXPECT_GE(valid(dark), valid(darker));
}

/// The grey level below which `fraction` of the pixels are.
double percentile(const std::vector<std::uint8_t>& img, double fraction) {
  std::vector<std::uint8_t> sorted = img;
  std::sort(sorted.begin(), sorted.end());
  const auto k = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(img.size())));
  return sorted[std::min(sorted.size() - 1, k == 0 ? 0 : k - 1)];
}

TEST(StereoCamera, AutoExposureRaisesTheGainInTheDarkUpToItsLimit) {
  WorldSpec night = industrial_arena();
  night.onboard_light = 0.0;
  const World w(night);
  StereoCameraSpec s = small_spec();
  StereoCameraSpec manual = s;
  manual.auto_exposure.enabled = false;
  StereoCamera cam(s, w), fixed(manual, w);
  const Mat3 R = s.R_base_cam;
  const Vec3 p = Vec3(0, 0, 0.6) + s.t_base_cam;
  CameraFrame f, g;
  cam.render(R, p, Vec3::Zero(), 800.0, f);
  const double first = mean(f.grey);
  EXPECT_EQ(f.exposure_s, s.exposure_s);
  EXPECT_EQ(f.analog_gain, 1.0);
  const AutoExposureSpec& ae = s.auto_exposure;
  ASSERT_LT(percentile(f.grey, ae.metered_fraction), ae.target_grey / ae.tolerance);  // too dark
  for (int k = 0; k < 12; ++k) cam.render(R, p, Vec3::Zero(), 800.0 + 0.1 * k, f);
  fixed.render(R, p, Vec3::Zero(), 801.2, g);
  // 10 ms is already the longest exposure: the gain goes to its limit, 2, and no further.
  EXPECT_EQ(f.exposure_s, s.auto_exposure.max_exposure_s);
  EXPECT_DOUBLE_EQ(f.analog_gain, s.auto_exposure.max_gain);
  // Still dark: the limit, not the target.
  EXPECT_LT(percentile(f.grey, ae.metered_fraction), ae.target_grey / ae.tolerance);
  EXPECT_GT(mean(f.grey), 1.8 * first);
  EXPECT_EQ(g.analog_gain, 1.0);
  EXPECT_LT(mean(g.grey), 1.1 * first);
}

TEST(StereoCamera, AutoExposureShortensTheShutterInBrightLightAndBlursLess) {
  const World lab(lab_arena());
  StereoCameraSpec s = small_spec();
  s.gain = 700.0;  // a scene three times brighter than the camera was set for
  StereoCamera cam(s, lab);
  const Mat3 R = look(0.0, 0.6);
  const Vec3 p(0.5, 0.0, 1.0);
  const Vec3 omega(0.0, 1.0, 0.0);
  CameraFrame f;
  cam.render(R, p, omega, 0.0, f);
  const double first_blur = f.blur_px;
  const AutoExposureSpec& ae = s.auto_exposure;
  ASSERT_GT(percentile(f.grey, ae.metered_fraction), ae.tolerance * ae.target_grey);
  for (int k = 0; k < 20; ++k) {
    const double next_exposure = cam.exposure_s(), next_gain = cam.analog_gain();
    cam.render(R, p, omega, 0.1 * k, f);
    ASSERT_EQ(f.exposure_s, next_exposure);  // what the camera said the next frame would get
    ASSERT_EQ(f.analog_gain, next_gain);
  }
  const double metered = percentile(f.grey, ae.metered_fraction);
  std::printf("bright scene: exposure %.2f ms, gain %.2f, 85th percentile %.0f\n",
              1e3 * f.exposure_s, f.analog_gain, metered);
  EXPECT_LT(f.exposure_s, 0.6 * s.exposure_s);
  EXPECT_EQ(f.analog_gain, 1.0);
  EXPECT_GE(metered, ae.target_grey / ae.tolerance - 2.0);
  EXPECT_LE(metered, ae.target_grey * ae.tolerance + 2.0);
  // The blur is the image motion over the exposure: it shrinks with it.
  EXPECT_NEAR(f.blur_px, first_blur * f.exposure_s / s.exposure_s, 1e-9 * first_blur);
}

TEST(StereoCamera, AutoExposureHoldsWithinItsToleranceAndChangesNoPixel) {
  const World lab(lab_arena());
  StereoCameraSpec s = small_spec();
  StereoCameraSpec manual = s;
  manual.auto_exposure.enabled = false;
  StereoCamera cam(s, lab), fixed(manual, lab);
  CameraFrame f, g;
  for (int k = 0; k < 10; ++k) {
    const Mat3 R = look(0.1 * k, 0.3);
    cam.render(R, Vec3(0, 0, 1), Vec3(0, 0.2, 0), 0.1 * k, f);
    fixed.render(R, Vec3(0, 0, 1), Vec3(0, 0.2, 0), 0.1 * k, g);
    const AutoExposureSpec& ae = s.auto_exposure;
    const double metered = percentile(f.grey, ae.metered_fraction);
    ASSERT_GT(metered, ae.target_grey / ae.tolerance);
    ASSERT_LT(metered, ae.target_grey * ae.tolerance);
    ASSERT_EQ(f.exposure_s, s.exposure_s);
    ASSERT_EQ(f.grey, g.grey) << "frame " << k;
  }
}

}  // namespace
}  // namespace legato::sim
