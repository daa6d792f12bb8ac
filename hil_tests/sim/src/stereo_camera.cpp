// The Multisense SL's left camera and its SGM depth image by ray casting (paper §III, Table I).
#include "legato/sim/stereo_camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace legato::sim {
namespace {

constexpr double kMaxRayRange = 30.0;  // m: beyond the arenas' diagonals
constexpr int kMaxBlurSamples = 64;    // bound on the cost of a very fast turn

/// Standard normal by Box-Muller from the 64-bit engine, two values per draw: the same numbers
/// on every standard library (std::normal_distribution is implementation-defined).
class Gaussian {
 public:
  double operator()(std::mt19937_64& rng) {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const std::uint64_t bits = rng();
    // Two 32-bit uniforms, u1 in (0, 1] so that log(u1) is finite.
    const double u1 = (static_cast<double>(bits >> 32) + 1.0) * 0x1.0p-32;
    const double u2 = static_cast<double>(bits & 0xffffffffULL) * 0x1.0p-32;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Bilinear sample of a row-major image, coordinates clamped to the image.
float bilinear(const std::vector<float>& img, int w, int h, double x, double y) {
  x = std::clamp(x, 0.0, static_cast<double>(w - 1));
  y = std::clamp(y, 0.0, static_cast<double>(h - 1));
  const int x0 = std::min(static_cast<int>(x), w - 2 < 0 ? 0 : w - 2);
  const int y0 = std::min(static_cast<int>(y), h - 2 < 0 ? 0 : h - 2);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double ax = x - x0, ay = y - y0;
  const auto at = [&](int xi, int yi) {
    return static_cast<double>(img[static_cast<std::size_t>(yi) * static_cast<std::size_t>(w) +
                                   static_cast<std::size_t>(xi)]);
  };
  const double top = at(x0, y0) + (at(x1, y0) - at(x0, y0)) * ax;
  const double bot = at(x0, y1) + (at(x1, y1) - at(x0, y1)) * ax;
  return static_cast<float>(top + (bot - top) * ay);
}

}  // namespace

StereoCameraSpec::StereoCameraSpec() {
  // Base frame x forward, y left, z up; optical frame x right, y down, z forward. The head looks
  // ahead, pitched 15 deg down (paper §III: the Multisense SL on HyQ's front).
  const double pitch = 15.0 * std::numbers::pi / 180.0;
  const Vec3 z_cam(std::cos(pitch), 0.0, -std::sin(pitch));  // optical axis
  const Vec3 x_cam(0.0, -1.0, 0.0);                          // image right = base right
  const Vec3 y_cam = z_cam.cross(x_cam);                     // image down
  R_base_cam.col(0) = x_cam;
  R_base_cam.col(1) = y_cam;
  R_base_cam.col(2) = z_cam;
}

StereoCamera::StereoCamera(const StereoCameraSpec& spec, const World& world)
    : spec_(spec), world_(world), rng_(spec.seed), exposure_s_(spec.exposure_s) {}

double StereoCamera::brightness() const {
  return spec_.exposure_s > 0.0 ? exposure_s_ / spec_.exposure_s * analog_gain_ : 1.0;
}

void StereoCamera::adjust_exposure(const CameraFrame& frame) {
  const AutoExposureSpec& ae = spec_.auto_exposure;
  if (!ae.enabled || frame.grey.empty() || spec_.exposure_s <= 0.0) return;
  // The metered percentile from the grey levels' histogram.
  std::array<std::size_t, 256> histogram{};
  for (const std::uint8_t g : frame.grey) ++histogram[g];
  const auto wanted = static_cast<std::size_t>(
      std::ceil(ae.metered_fraction * static_cast<double>(frame.grey.size())));
  std::size_t below = 0;
  int level = 0;
  for (; level < 255; ++level) {
    below += histogram[static_cast<std::size_t>(level)];
    if (below >= wanted) break;
  }
  const double metered = std::max(1.0, static_cast<double>(level));
  const double ratio = ae.target_grey / metered;
  if (ratio <= ae.tolerance && ratio >= 1.0 / ae.tolerance) return;
  const double wanted_brightness =
      brightness() * std::pow(ratio, 1.0 / std::max(1.0, ae.decay_frames));
  // The exposure time first (it costs blur, not noise), then the gain.
  const double exposure = std::clamp(wanted_brightness * spec_.exposure_s, ae.min_exposure_s,
                                     std::max(ae.min_exposure_s, ae.max_exposure_s));
  exposure_s_ = exposure;
  analog_gain_ =
      std::clamp(wanted_brightness * spec_.exposure_s / exposure, 1.0, std::max(1.0, ae.max_gain));
}

void StereoCamera::render(const Mat3& R_w_cam, const Vec3& p_w_cam,
                          const Vec3& angular_velocity_cam, double t_s, CameraFrame& frame) {
  const int w = spec_.width, h = spec_.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  frame.capture_time_ns = std::llround(t_s * 1e9);
  frame.arrival_time_ns = frame.capture_time_ns + std::llround(spec_.latency_s * 1e9);
  frame.width = w;
  frame.height = h;
  frame.grey.resize(n);
  frame.depth.resize(n);
  radiance_.resize(n);

  const double ambient = world_.ambient_light(t_s);
  frame.ambient = ambient;
  const double lamp = world_.spec().onboard_light;
  frame.exposure_s = exposure_s_;
  frame.analog_gain = analog_gain_;
  const double scale = spec_.gain * brightness();
  const Vec3 up = Vec3::UnitZ();
  Gaussian gauss;

  // Sharp image and depth, pixel by pixel in row-major order (the noise order is fixed).
  RayHit hit;
  for (int v = 0; v < h; ++v) {
    const double yn = (v - spec_.cy) / spec_.fy;
    for (int u = 0; u < w; ++u) {
      const std::size_t k =
          static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
      const double xn = (u - spec_.cx) / spec_.fx;
      // Ray (xn, yn, 1) in the optical frame: its length is 1 / cos(angle to the axis), so the
      // depth along the optical axis is the distance divided by it.
      const double len = std::sqrt(xn * xn + yn * yn + 1.0);
      const Vec3 dir_w = R_w_cam * Vec3(xn / len, yn / len, 1.0 / len);
      float rad = 0.0F, depth = 0.0F;
      // The pixel's footprint: where the ray of the next pixel (dir + step, in the world) meets
      // the plane of the hit, less the hit. Zero at grazing incidence (a point sample).
      const auto pixel_step = [&](const Vec3& step) -> Vec3 {
        const Vec3 ray = R_w_cam * Vec3(xn, yn, 1.0) + step;
        const double across = hit.normal.dot(ray);
        if (std::abs(across) < 1e-6) return Vec3::Zero();
        const double along = hit.normal.dot(hit.point - p_w_cam) / across;
        if (!(along > 0.0) || !std::isfinite(along)) return Vec3::Zero();
        const Vec3 offset = p_w_cam + along * ray - hit.point;
        return offset.norm() < 1.0 ? offset : Vec3::Zero();
      };
      if (world_.raycast(p_w_cam, dir_w, kMaxRayRange, hit)) {
        const double d = hit.distance;
        const double sky = 0.55 + 0.45 * std::max(0.0, hit.normal.dot(up));
        const double facing = std::max(0.0, -hit.normal.dot(dir_w));
        const double light = ambient * sky + lamp * facing / std::max(d * d, 0.25);
        rad = static_cast<float>(
            scale *
            world_.albedo(hit, pixel_step(R_w_cam * Vec3(1.0 / spec_.fx, 0.0, 0.0)),
                          pixel_step(R_w_cam * Vec3(0.0, 1.0 / spec_.fy, 0.0))) *
            light);
        const double z = d / len;
        if (z >= spec_.min_depth && z <= spec_.max_depth) {
          // SGM's error grows with the square of the depth: sigma_z = k z^2.
          double zn = z;
          if (spec_.depth_noise_k > 0.0) zn += spec_.depth_noise_k * z * z * gauss(rng_);
          if (zn >= spec_.min_depth && zn <= spec_.max_depth) depth = static_cast<float>(zn);
        }
      }
      radiance_[k] = rad;
      frame.depth[k] = depth;
    }
  }

  // SGM finds no match where the image has no texture above the sensor noise (feature-less
  // concrete, dark phases): no depth where the sharp image's 3 x 3 contrast is below
  // sgm_min_contrast grey levels. The analog gain amplifies the noise as much as the texture, so
  // the threshold grows with it; a longer exposure gathers more light over the same noise.
  const double min_contrast = spec_.sgm_min_contrast * analog_gain_;
  if (spec_.sgm_min_contrast > 0.0) {
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::size_t k =
            static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
        if (frame.depth[k] == 0.0F) continue;
        float lo = radiance_[k], hi = radiance_[k];
        for (int dv = -1; dv <= 1; ++dv) {
          for (int du = -1; du <= 1; ++du) {
            const int uu = std::clamp(u + du, 0, w - 1), vv = std::clamp(v + dv, 0, h - 1);
            const float r = radiance_[static_cast<std::size_t>(vv) * static_cast<std::size_t>(w) +
                                      static_cast<std::size_t>(uu)];
            lo = std::min(lo, r);
            hi = std::max(hi, r);
          }
        }
        if (static_cast<double>(hi - lo) < min_contrast) frame.depth[k] = 0.0F;
      }
    }
  }

  // Motion blur: the camera's rotation moves pixel (x, y) (normalised coordinates) in the image
  // at fx (x y wx - (1 + x^2) wy + y wz), fy ((1 + y^2) wx - x y wy - x wz), whatever the depth
  // (rotation only; the translation's flow over 10 ms is negligible). Over the exposure each
  // pixel integrates the sharp image along its flow segment, centred on mid-exposure.
  const double T = exposure_s_;
  const double wx = angular_velocity_cam.x(), wy = angular_velocity_cam.y(),
               wz = angular_velocity_cam.z();
  auto flow = [&](double xn, double yn, double& du, double& dv) {
    du = spec_.fx * T * (xn * yn * wx - (1.0 + xn * xn) * wy + yn * wz);
    dv = spec_.fy * T * ((1.0 + yn * yn) * wx - xn * yn * wy - xn * wz);
  };
  double blur = 0.0;
  for (int v = 0; v < h; ++v) {
    const double yn = (v - spec_.cy) / spec_.fy;
    for (int u = 0; u < w; ++u) {
      const std::size_t k =
          static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
      double value = static_cast<double>(radiance_[k]);
      double du = 0.0, dv = 0.0;
      flow((u - spec_.cx) / spec_.fx, yn, du, dv);
      const double length = std::sqrt(du * du + dv * dv);
      blur = std::max(blur, length);
      // About one bilinear sample per pixel of the segment, its ends included; none below
      // 0.05 px.
      if (length >= 0.05) {
        const int samples = std::min(kMaxBlurSamples, 1 + static_cast<int>(std::ceil(length)));
        double sum = 0.0;
        for (int s = 0; s < samples; ++s) {
          const double f = static_cast<double>(s) / (samples - 1) - 0.5;
          sum += static_cast<double>(bilinear(radiance_, w, h, u + f * du, v + f * dv));
        }
        value = sum / samples;
      }
      if (spec_.read_noise > 0.0) value += analog_gain_ * spec_.read_noise * gauss(rng_);
      frame.grey[k] = static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 255.0)));
    }
  }
  frame.blur_px = blur;
  adjust_exposure(frame);
}

}  // namespace legato::sim
