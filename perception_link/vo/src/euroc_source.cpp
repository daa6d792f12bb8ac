// EuRoC MAV layout: mav0/cam0 and mav0/cam1, each data.csv (#timestamp [ns],filename), data/ and
// sensor.yaml (%YAML:1.0: T_BS, resolution, intrinsics, distortion_coefficients). cam0's list is
// the sequence; a cam1 image that is missing skips the frame.
#include <fstream>
#include <opencv2/core/persistence.hpp>
#include <sstream>
#include <vector>

#include "legato/vo/frame_source.hpp"
#include "legato/vo/stereo_depth.hpp"

namespace legato::vo {
namespace {

struct EurocCamera {
  cv::Matx44d T_BS;
  cv::Size size;
  cv::Matx33d K;
  cv::Vec4d D;
};

bool read_sensor_yaml(const std::string& path, EurocCamera& c, std::string& error) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) {
      error = path + ": cannot be opened";
      return false;
    }
    std::vector<double> t, res, in, d;
    fs["T_BS"]["data"] >> t;
    fs["resolution"] >> res;
    fs["intrinsics"] >> in;
    fs["distortion_coefficients"] >> d;
    if (t.size() != 16 || res.size() != 2 || in.size() != 4 || d.size() != 4) {
      error = path +
              ": expected T_BS.data (16), resolution (2), intrinsics (4) and "
              "distortion_coefficients (4)";
      return false;
    }
    for (int i = 0; i < 16; ++i) c.T_BS(i / 4, i % 4) = t[static_cast<std::size_t>(i)];
    c.size = cv::Size(static_cast<int>(res[0]), static_cast<int>(res[1]));
    c.K = cv::Matx33d(in[0], 0, in[2], 0, in[1], in[3], 0, 0, 1);
    c.D = cv::Vec4d(d[0], d[1], d[2], d[3]);
    return true;
  } catch (const cv::Exception& e) {
    error = path + ": " + e.what();
    return false;
  }
}

struct ImageEntry {
  std::int64_t t_ns;
  std::string file;
};

class EurocSource final : public FrameSource {
 public:
  EurocSource(std::string dir, std::vector<ImageEntry> entries, const StereoCalibration& c,
              const cv::Matx44d& T_B0)
      : dir_(std::move(dir)), entries_(std::move(entries)), stereo_(c, SgbmSettings{}) {
    info_.layout = "euroc";
    info_.camera = stereo_.camera();
    info_.depth_noise_k = 0.5 / (info_.camera.fx * stereo_.baseline_m());
    info_.max_depth_m = 10.0;
    info_.frames = entries_.size();
    // The rectified left camera in the body frame: R_B_rect = R_B0 R0^T.
    const cv::Matx33d R_B0 = T_B0.get_minor<3, 3>(0, 0);
    const cv::Matx33d R = R_B0 * stereo_.rectifying_rotation().t();
    for (int i = 0; i < 3; ++i) {
      info_.mounting.t_base_cam[i] = T_B0(i, 3);
      for (int j = 0; j < 3; ++j) info_.mounting.R_base_cam(i, j) = R(i, j);
    }
  }
  ReadResult next(SourceFrame& out, std::string& error) override {
    if (index_ >= entries_.size()) return ReadResult::kEnd;
    const ImageEntry& e = entries_[index_++];
    out.capture_ns = e.t_ns;
    out.name = dir_ + "/mav0/cam0/data/" + e.file;
    return read_stereo_frame(out.name, dir_ + "/mav0/cam1/data/" + e.file, stereo_, out, error);
  }

 private:
  std::string dir_;
  std::vector<ImageEntry> entries_;
  StereoDepth stereo_;
  std::size_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_euroc_source(const std::string& dir, std::string& error) {
  EurocCamera c0, c1;
  if (!read_sensor_yaml(dir + "/mav0/cam0/sensor.yaml", c0, error) ||
      !read_sensor_yaml(dir + "/mav0/cam1/sensor.yaml", c1, error))
    return nullptr;
  std::ifstream f(dir + "/mav0/cam0/data.csv");
  std::vector<ImageEntry> entries;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    try {
      ImageEntry e{std::stoll(line.substr(0, comma)), line.substr(comma + 1)};
      while (!e.file.empty() && (e.file.back() == '\r' || e.file.back() == ' ')) e.file.pop_back();
      if (!entries.empty() && e.t_ns <= entries.back().t_ns) continue;  // out of order: dropped
      entries.push_back(e);
    } catch (const std::exception&) {
      continue;  // a malformed row
    }
  }
  if (entries.empty()) {
    error = dir + "/mav0/cam0/data.csv: no frames";
    return nullptr;
  }
  // x_cam1 = T_1B T_B0 x_cam0.
  const cv::Matx44d T_10 = c1.T_BS.inv() * c0.T_BS;
  StereoCalibration s;
  s.size = c0.size;
  s.K0 = c0.K;
  s.D0 = c0.D;
  s.K1 = c1.K;
  s.D1 = c1.D;
  s.R_10 = T_10.get_minor<3, 3>(0, 0);
  s.t_10 = cv::Vec3d(T_10(0, 3), T_10(1, 3), T_10(2, 3));
  return std::make_unique<EurocSource>(dir, std::move(entries), s, c0.T_BS);
}

}  // namespace legato::vo
