// TUM RGB-D layout: rgb.txt and depth.txt ("timestamp path", # comments), depth PNGs of 16 bit at
// 5000 per metre; each colour image takes the depth image nearest in time (within 20 ms).
// Intrinsics from intrinsics.txt ("fx fy cx cy") or, for the TUM sequences, from the freiburg1/2/3
// calibration that the folder's name gives (TUM's published values).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "legato/vo/frame_source.hpp"

namespace legato::vo {
namespace {

struct Stamped {
  std::int64_t t_ns;
  std::string path;
};

std::vector<Stamped> read_list(const std::string& path) {
  std::vector<Stamped> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t = 0.0;
    std::string p;
    if (!(s >> t >> p) || !std::isfinite(t)) continue;
    out.push_back({std::llround(t * 1e9), p});
  }
  return out;
}

struct Pair {
  std::int64_t t_ns;
  std::string rgb, depth;
};

class TumSource final : public FrameSource {
 public:
  TumSource(std::string dir, std::vector<Pair> pairs, const PinholeCamera& cam)
      : dir_(std::move(dir)), pairs_(std::move(pairs)) {
    info_.layout = "tum";
    info_.camera = cam;
    info_.depth_noise_k = 0.0029;  // structured-light sensors: sigma_z ~ 2.85e-3 z^2
    info_.max_depth_m = 6.0;
    info_.frames = pairs_.size();
  }
  ReadResult next(SourceFrame& out, std::string& error) override {
    if (index_ >= pairs_.size()) return ReadResult::kEnd;
    const Pair& p = pairs_[index_++];
    out.capture_ns = p.t_ns;
    out.name = dir_ + "/" + p.rgb;
    out.grey = read_grey(out.name, error);
    if (out.grey.empty()) return ReadResult::kSkipped;
    out.depth = read_depth16(dir_ + "/" + p.depth, 1.0 / 5000.0, "PNG", error);
    return out.depth.empty() ? ReadResult::kSkipped : ReadResult::kFrame;
  }

 private:
  std::string dir_;
  std::vector<Pair> pairs_;
  std::size_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_tum_source(const std::string& dir, std::string& error) {
  PinholeCamera cam{640, 480, 0.0, 0.0, 0.0, 0.0};
  std::ifstream in(dir + "/intrinsics.txt");
  const std::string name = std::filesystem::path(dir).filename().string();
  if (in) {
    if (!(in >> cam.fx >> cam.fy >> cam.cx >> cam.cy) || cam.fx <= 0.0 || cam.fy <= 0.0) {
      error = dir + "/intrinsics.txt: expected fx fy cx cy";
      return nullptr;
    }
  } else if (name.find("freiburg1") != std::string::npos) {
    cam = {640, 480, 517.3, 516.5, 318.6, 255.3};
  } else if (name.find("freiburg2") != std::string::npos) {
    cam = {640, 480, 520.9, 521.0, 325.1, 249.7};
  } else if (name.find("freiburg3") != std::string::npos) {
    cam = {640, 480, 535.4, 539.2, 320.1, 247.6};
  } else {
    error = dir + ": no intrinsics.txt (fx fy cx cy) and no freiburg1/2/3 in the folder's name";
    return nullptr;
  }
  const std::vector<Stamped> rgb = read_list(dir + "/rgb.txt");
  const std::vector<Stamped> depth = read_list(dir + "/depth.txt");
  std::vector<Pair> pairs;
  std::size_t j = 0;
  for (const Stamped& r : rgb) {
    while (j + 1 < depth.size() &&
           std::llabs(depth[j + 1].t_ns - r.t_ns) <= std::llabs(depth[j].t_ns - r.t_ns))
      ++j;
    if (j < depth.size() && std::llabs(depth[j].t_ns - r.t_ns) <= 20'000'000 &&
        (pairs.empty() || r.t_ns > pairs.back().t_ns))
      pairs.push_back({r.t_ns, r.path, depth[j].path});
  }
  if (pairs.empty()) {
    error = dir + ": no colour image has a depth image within 20 ms";
    return nullptr;
  }
  // The size from the first image that reads.
  for (const Pair& p : pairs) {
    std::string e;
    const cv::Mat g = read_grey(dir + "/" + p.rgb, e);
    if (!g.empty()) {
      cam.width = g.cols;
      cam.height = g.rows;
      break;
    }
  }
  return std::make_unique<TumSource>(dir, std::move(pairs), cam);
}

}  // namespace legato::vo
