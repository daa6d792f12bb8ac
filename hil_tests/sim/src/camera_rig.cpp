#include "legato/sim/camera_rig.hpp"

#include <cmath>

namespace legato::sim {

StereoCameraSpec camera_spec_for_size(int width, int height, double rate_hz) {
  StereoCameraSpec s;
  s.width = width;
  s.height = height;
  s.cx = 0.5 * (width - 1);
  s.cy = 0.5 * (height - 1);
  s.fx = s.fy = 580.0 * width / 1024.0;
  s.rate_hz = rate_hz;
  return s;
}

void render_at_sample(StereoCamera& camera, const RobotSimulator& sim, const RobotModel& model,
                      const GroundTruth& truth, double t_s, CameraFrame& frame,
                      const Vec3& shake_cam) {
  const StereoCameraSpec& spec = camera.spec();
  const Mat3 R_wb = truth.orientation.toRotationMatrix();
  const Mat3 R_wc = R_wb * spec.R_base_cam;
  const Vec3 p_wc = truth.position + R_wb * spec.t_base_cam;
  // The trunk's rotation, and its vibration after touchdowns, blur the image.
  const Vec3 w_base = truth.angular_velocity_base + model.R_base_imu * sim.vibration_rate();
  const Vec3 w_cam = spec.R_base_cam.transpose() * w_base + shake_cam;
  camera.render(R_wc, p_wc, w_cam, t_s, frame);
  frame.capture_time_ns = truth.time_ns;
  frame.arrival_time_ns = truth.time_ns + std::llround(spec.latency_s * 1e9);
}

}  // namespace legato::sim
