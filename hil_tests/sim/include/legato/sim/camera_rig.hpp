#pragma once
// The stereo head on the simulated robot: its spec at a chosen image size and the frame rendered
// from the robot's true state at a sample (camera pose from the base pose and the mounting, blur
// from the trunk's rotation and touchdown vibration).
#include "legato/sim/robot_simulator.hpp"
#include "legato/sim/stereo_camera.hpp"

namespace legato::sim {

/// The Multisense SL head at w x h: the 1024 x 1024 optics scaled (fx = fy = 580 w / 1024),
/// principal point at the centre, at rate_hz.
StereoCameraSpec camera_spec_for_size(int width, int height, double rate_hz);

/// Renders the frame seen at the simulator's last sample (t_s: its time in the run) and stamps
/// it on the control clock: capture = the sample's time, arrival = capture + latency.
/// `shake_cam` adds a rotation rate (optical frame) seen only during the exposure: a jolt of the
/// trunk (a mis-timed footstep, rough ground) that blurs the frame without moving the robot.
void render_at_sample(StereoCamera& camera, const RobotSimulator& sim, const RobotModel& model,
                      const GroundTruth& truth, double t_s, CameraFrame& frame,
                      const Vec3& shake_cam = Vec3::Zero());

}  // namespace legato::sim
