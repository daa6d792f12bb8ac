// KITTI odometry layout: calib.txt (P0, P1), image_l/NNNNNN.png, image_r/NNNNNN.png, 10 Hz.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "legato/vo/frame_source.hpp"
#include "legato/vo/stereo_depth.hpp"

namespace legato::vo {
namespace {

namespace fs = std::filesystem;

class KittiSource final : public FrameSource {
 public:
  KittiSource(std::string dir, std::vector<std::string> names, const StereoCalibration& c)
      : dir_(std::move(dir)), names_(std::move(names)), stereo_(c, settings()) {
    info_.layout = "kitti";
    info_.camera = stereo_.camera();
    // SGBM's disparity noise of ~0.5 px: sigma_z = z^2 0.5 / (f b).
    info_.depth_noise_k = 0.5 / (info_.camera.fx * stereo_.baseline_m());
    info_.max_depth_m = 40.0;
    info_.frames = names_.size();
  }
  ReadResult next(SourceFrame& out, std::string& error) override {
    if (index_ >= names_.size()) return ReadResult::kEnd;
    const std::string& n = names_[index_];
    out.capture_ns = static_cast<std::int64_t>(index_) * 100'000'000;  // 10 Hz
    out.name = dir_ + "/image_l/" + n;
    ++index_;
    return read_stereo_frame(out.name, dir_ + "/image_r/" + n, stereo_, out, error);
  }

 private:
  static SgbmSettings settings() {
    SgbmSettings s;
    s.num_disparities = 128;
    return s;
  }
  std::string dir_;
  std::vector<std::string> names_;
  StereoDepth stereo_;
  std::size_t index_ = 0;
};

bool read_projection(std::istream& in, double p[12]) {
  std::string line;
  if (!std::getline(in, line)) return false;
  std::istringstream s(line);
  std::string tag;
  if (line.find(':') != std::string::npos) s >> tag;  // "P0:" in the original KITTI files
  for (int i = 0; i < 12; ++i)
    if (!(s >> p[i])) return false;
  return true;
}

}  // namespace

std::unique_ptr<FrameSource> open_kitti_source(const std::string& dir, std::string& error) {
  std::ifstream f(dir + "/calib.txt");
  double p0[12], p1[12];
  if (!f || !read_projection(f, p0) || !read_projection(f, p1) || p0[0] <= 0.0 || p1[3] >= 0.0) {
    error = dir + "/calib.txt: expected two rows of 12 numbers (P0, P1 with P1[0,3] = -fx b < 0)";
    return nullptr;
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir + "/image_l"))
    if (e.path().extension() == ".png") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) {
    error = dir + "/image_l: no PNG images";
    return nullptr;
  }
  // The size from the first image that reads.
  cv::Mat first;
  for (const std::string& n : names) {
    std::string e;
    std::string path = dir;
    path += "/image_l/";
    path += n;
    first = read_grey(path, e);
    if (!first.empty()) break;
  }
  if (first.empty()) {
    error = dir + "/image_l: no readable image";
    return nullptr;
  }
  StereoCalibration c;
  c.size = first.size();
  c.K0 = cv::Matx33d(p0[0], p0[1], p0[2], p0[4], p0[5], p0[6], 0, 0, 1);
  c.K1 = cv::Matx33d(p1[0], p1[1], p1[2], p1[4], p1[5], p1[6], 0, 0, 1);
  c.t_10 = cv::Vec3d(p1[3] / p1[0], 0.0, 0.0);  // x_cam1 = x_cam0 - b
  return std::make_unique<KittiSource>(dir, std::move(names), c);
}

}  // namespace legato::vo
