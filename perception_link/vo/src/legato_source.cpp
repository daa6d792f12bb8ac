// legato's own layout (`legato-sim record`, docs/dataset.md): dataset.yaml (camera: intrinsics,
// depth_noise_k, t_base_cam, R_base_cam), camera/frames.csv, camera/grey/*.pgm (8 bit) and
// camera/depth/*.pgm (16 bit, mm, 0 = none).
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "legato/vo/frame_source.hpp"

namespace legato::vo {
namespace {

struct Entry {
  std::int64_t t_ns;
  std::string grey, depth;
};

class LegatoSource final : public FrameSource {
 public:
  LegatoSource(std::string dir, std::vector<Entry> e, const SourceInfo& info)
      : dir_(std::move(dir)), entries_(std::move(e)) {
    info_ = info;
    info_.frames = entries_.size();
  }
  ReadResult next(SourceFrame& out, std::string& error) override {
    if (index_ >= entries_.size()) return ReadResult::kEnd;
    const Entry& e = entries_[index_++];
    out.capture_ns = e.t_ns;
    out.name = dir_ + "/camera/" + e.grey;
    out.grey = read_grey(out.name, error);
    if (out.grey.empty()) return ReadResult::kSkipped;
    out.depth = read_depth16(dir_ + "/camera/" + e.depth, 0.001, "PGM (mm)", error);
    return out.depth.empty() ? ReadResult::kSkipped : ReadResult::kFrame;
  }

 private:
  std::string dir_;
  std::vector<Entry> entries_;
  std::size_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_legato_source(const std::string& dir, std::string& error) {
  SourceInfo info;
  info.layout = "legato";
  try {
    const YAML::Node root = YAML::LoadFile(dir + "/dataset.yaml");
    const YAML::Node c = root["camera"];
    if (!c) {
      error = dir + "/dataset.yaml: no camera section (recorded with --no-camera?)";
      return nullptr;
    }
    info.camera = {c["width"].as<int>(), c["height"].as<int>(), c["fx"].as<double>(),
                   c["fy"].as<double>(), c["cx"].as<double>(),  c["cy"].as<double>()};
    info.depth_noise_k = c["depth_noise_k"].as<double>();
    const auto t = c["t_base_cam"].as<std::vector<double>>();
    const auto R = c["R_base_cam"].as<std::vector<double>>();
    if (t.size() != 3 || R.size() != 9 || !info.camera.valid()) {
      error = dir +
              "/dataset.yaml: camera needs width, height, fx, fy, cx, cy, t_base_cam (3) "
              "and R_base_cam (9)";
      return nullptr;
    }
    for (int i = 0; i < 3; ++i) {
      info.mounting.t_base_cam[i] = t[static_cast<std::size_t>(i)];
      for (int j = 0; j < 3; ++j) {
        const int k = 3 * i + j;
        info.mounting.R_base_cam(i, j) = R[static_cast<std::size_t>(k)];
      }
    }
  } catch (const YAML::Exception& e) {
    error = dir + "/dataset.yaml: " + e.what();
    return nullptr;
  }
  std::ifstream f(dir + "/camera/frames.csv");
  std::vector<Entry> entries;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> col;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) col.push_back(x);
    if (col.size() < 7) continue;
    try {
      Entry e{std::stoll(col[1]), col[5], col[6]};
      if (!entries.empty() && e.t_ns <= entries.back().t_ns) continue;
      entries.push_back(e);
    } catch (const std::exception&) {
      continue;  // the header, or a malformed row
    }
  }
  if (entries.empty()) {
    error = dir + "/camera/frames.csv: no frames";
    return nullptr;
  }
  return std::make_unique<LegatoSource>(dir, std::move(entries), info);
}

}  // namespace legato::vo
