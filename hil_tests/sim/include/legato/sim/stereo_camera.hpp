#pragma once
// The Multisense SL stereo head (paper §III, Table I): a left grey image and the depth image its
// FPGA computes by SGM, rendered by ray casting the textured world. 10 Hz, 1024 x 1024 by default,
// depth noise sigma_z = k z^2, 125 ms from capture to availability, motion blur from the camera's
// rotation during the exposure, ambient light of the world plus the robot's lamp, and the
// camera's auto exposure (exposure time, then analog gain).
#include <cstdint>
#include <random>
#include <vector>

#include "legato/sim/world.hpp"

namespace legato::sim {

/// The camera's auto exposure, after the MultiSense's (LibMultiSense AutoExposureConfig: the
/// exposure time up to max_exposure_s, 10 ms by default, then the gain up to max_gain, 2; a decay
/// of 3 frames; a target intensity of 0.5 of full scale). It meters the 85th percentile of each
/// frame's grey levels and sets the next frame's exposure: while the percentile is within a
/// factor `tolerance` of the target it holds; outside, it moves the brightness a 1/decay part of
/// the way (in log) toward the target. Brightness = exposure / StereoCameraSpec::exposure_s x
/// gain: 1 is the camera of `gain` below (what it was before auto exposure).
struct AutoExposureSpec {
  bool enabled = true;
  double target_grey = 127.5;      // 0.5 of 255, for the 85th percentile
  double metered_fraction = 0.85;  // the percentile metered
  double tolerance = 1.25;         // hold while the percentile is within target / 1.25 .. x 1.25
  double decay_frames = 3.0;
  double min_exposure_s = 20e-6;
  double max_exposure_s = 0.01;
  double max_gain = 2.0;  // analog gain; it multiplies the read noise too
};

struct StereoCameraSpec {
  int width = 1024;
  int height = 1024;
  double fx = 580.0, fy = 580.0;  // px (the SL's calibrations give 556-610)
  double cx = 511.5, cy = 511.5;  // px
  double baseline = 0.07;         // m (the depth image is the left camera's)
  double rate_hz = 10.0;
  double latency_s = 0.125;  // capture to availability on the perception computer
  double exposure_s = 0.01;  // shutter time at brightness 1 (and the start)
  AutoExposureSpec auto_exposure;
  double depth_noise_k = 0.0064;             // sigma_z = k z^2 (SGM with 7 cm baseline)
  double min_depth = 0.4, max_depth = 15.0;  // m; outside: no depth (0)
  /// SGM needs texture: no depth where the noise-free image's 3 x 3 contrast (max - min) is
  /// below this many grey levels, times the analog gain (0: depth everywhere).
  double sgm_min_contrast = 3.0;
  double read_noise = 2.0;  // grey levels, 1 sigma
  double gain = 230.0;      // grey level of albedo 1 under full light
  /// Camera pose in the base frame: optical frame z forward, x right, y down; looking ahead and
  /// 15 deg down from the front of the base.
  Mat3 R_base_cam = Mat3::Identity();
  Vec3 t_base_cam = Vec3(0.45, 0.035, 0.1);
  std::uint64_t seed = 3;
  StereoCameraSpec();
};

struct CameraFrame {
  std::int64_t capture_time_ns = 0;  // mid-exposure, control computer clock
  std::int64_t arrival_time_ns = 0;  // capture + latency
  int width = 0, height = 0;
  std::vector<std::uint8_t> grey;  // row-major, width * height
  std::vector<float> depth;        // metres along the optical axis; 0 = no depth
  double ambient = 1.0;            // the world's light level at capture
  double blur_px = 0.0;            // largest image motion over the exposure
  double exposure_s = 0.0;         // the exposure this frame was taken with
  double analog_gain = 1.0;        // and its gain
};

class StereoCamera {
 public:
  StereoCamera(const StereoCameraSpec& spec, const World& world);

  /// Renders a frame seen from the camera at T_w_cam (rotation world <- optical frame), with the
  /// camera's angular velocity in the optical frame for the motion blur, at time t_s of the run
  /// (mid-exposure). The frame's times are t_s and t_s + latency in ns: a caller on the control
  /// clock adds its start_ns. Grey: brightness * gain * albedo * light + analog gain * read noise
  /// (brightness and analog gain from the auto exposure, AutoExposureSpec), with light = ambient *
  /// (0.55 + 0.45 max(0, n.z)) + onboard_light * max(0, -n.ray) / max(d^2, 0.25) (the lamp at the
  /// camera), blurred along each pixel's rotational flow over this frame's exposure. Depth: z of
  /// the hit in the optical frame, plus N(0, (k z^2)^2), 0 when nothing is hit or it falls outside
  /// [min_depth, max_depth]. Deterministic from spec.seed and the sequence of calls; allocates
  /// only when the frame's size changes.
  void render(const Mat3& R_w_cam, const Vec3& p_w_cam, const Vec3& angular_velocity_cam,
              double t_s, CameraFrame& frame);
  [[nodiscard]] const StereoCameraSpec& spec() const { return spec_; }
  /// The exposure and gain the next frame will be taken with.
  [[nodiscard]] double exposure_s() const { return exposure_s_; }
  [[nodiscard]] double analog_gain() const { return analog_gain_; }

 private:
  /// Exposure / spec.exposure_s x analog gain (1 without an exposure time).
  [[nodiscard]] double brightness() const;
  /// Meters `frame` and sets the next frame's exposure and gain (AutoExposureSpec).
  void adjust_exposure(const CameraFrame& frame);

  StereoCameraSpec spec_;
  const World& world_;
  std::mt19937_64 rng_;
  std::vector<float> radiance_;  // scratch: sharp image
  double exposure_s_ = 0.0;
  double analog_gain_ = 1.0;
};

}  // namespace legato::sim
