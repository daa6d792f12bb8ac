#include "legato/vo/feature_matcher.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

namespace legato::vo {
namespace {

/// The current features of one level on a grid of cells as wide as the search radius.
struct LevelGrid {
  int cell = 16;
  int cols = 0, rows = 0;
  std::vector<std::vector<int>> cells;
};

double subpixel_offset(int minus, int centre, int plus) {
  // The SAD grows linearly away from its minimum: fit a symmetric V (equiangular line fitting),
  // which does not lock to whole pixels as a parabola through an L1 cost does.
  const double rise = static_cast<double>(std::max(minus, plus) - centre);
  if (rise <= 0.0) return 0.0;
  return std::clamp(0.5 * (minus - plus) / rise, -0.5, 0.5);
}

}  // namespace

void match_features(const FrameFeatures& ref, const FrameFeatures& cur, const PinholeCamera& camera,
                    const Eigen::Matrix3d& R_ref_cur, const Eigen::Vector3d& t_ref_cur,
                    double radius_px, int max_sad, std::vector<FeatureMatch>& out) {
  out.clear();
  const int levels = static_cast<int>(cur.pyramid.size());
  std::vector<LevelGrid> grids(static_cast<std::size_t>(levels));
  for (int l = 0; l < levels; ++l) {
    LevelGrid& g = grids[static_cast<std::size_t>(l)];
    const cv::Mat& img = cur.pyramid[static_cast<std::size_t>(l)];
    g.cell = std::max(8, static_cast<int>(std::ceil(radius_px / (1 << l))));
    g.cols = img.cols / g.cell + 1;
    g.rows = img.rows / g.cell + 1;
    const int cells = g.cols * g.rows;
    g.cells.assign(static_cast<std::size_t>(cells), {});
  }
  for (int i = 0; i < static_cast<int>(cur.features.size()); ++i) {
    const Feature& f = cur.features[static_cast<std::size_t>(i)];
    LevelGrid& g = grids[static_cast<std::size_t>(f.level)];
    const int cell = (f.y / g.cell) * g.cols + f.x / g.cell;
    g.cells[static_cast<std::size_t>(cell)].push_back(i);
  }
  std::vector<int> best_cur(ref.features.size(), -1);
  std::vector<int> best_cur_sad(ref.features.size(), INT_MAX);
  std::vector<int> best_ref(cur.features.size(), -1);
  std::vector<int> best_ref_sad(cur.features.size(), INT_MAX);
  const Eigen::Matrix3d R_cur_ref = R_ref_cur.transpose();
  for (int r = 0; r < static_cast<int>(ref.features.size()); ++r) {
    const Feature& fr = ref.features[static_cast<std::size_t>(r)];
    const Eigen::Vector3d x = R_cur_ref * (fr.point - t_ref_cur);
    if (x.z() < 0.05) continue;
    const Eigen::Vector2d uv = camera.project(x);
    const double s = 1.0 / (1 << fr.level);
    const double px = uv.x() * s;  // cv::pyrDown: pixel x of a level is 2x below it
    const double py = uv.y() * s;
    const LevelGrid& g = grids[static_cast<std::size_t>(fr.level)];
    const double rad = std::max(3.0, radius_px * s);
    const int c0 = static_cast<int>(std::floor((px - rad) / g.cell));
    const int c1 = static_cast<int>(std::floor((px + rad) / g.cell));
    const int r0 = static_cast<int>(std::floor((py - rad) / g.cell));
    const int r1 = static_cast<int>(std::floor((py + rad) / g.cell));
    for (int cy = std::max(0, r0); cy <= std::min(g.rows - 1, r1); ++cy) {
      for (int cx = std::max(0, c0); cx <= std::min(g.cols - 1, c1); ++cx) {
        const int cell = cy * g.cols + cx;
        for (int c : g.cells[static_cast<std::size_t>(cell)]) {
          const Feature& fc = cur.features[static_cast<std::size_t>(c)];
          const double dx = fc.x - px, dy = fc.y - py;
          if (dx * dx + dy * dy > rad * rad) continue;
          const int sad = patch_sad(fr.patch, fc.patch);
          if (sad > max_sad) continue;
          if (sad < best_cur_sad[static_cast<std::size_t>(r)]) {
            best_cur_sad[static_cast<std::size_t>(r)] = sad;
            best_cur[static_cast<std::size_t>(r)] = c;
          }
          if (sad < best_ref_sad[static_cast<std::size_t>(c)]) {
            best_ref_sad[static_cast<std::size_t>(c)] = sad;
            best_ref[static_cast<std::size_t>(c)] = r;
          }
        }
      }
    }
  }
  std::array<std::int16_t, kPatchArea> shifted{};
  for (int r = 0; r < static_cast<int>(ref.features.size()); ++r) {
    const int c = best_cur[static_cast<std::size_t>(r)];
    if (c < 0 || best_ref[static_cast<std::size_t>(c)] != r) continue;  // mutual best only
    const Feature& fr = ref.features[static_cast<std::size_t>(r)];
    const Feature& fc = cur.features[static_cast<std::size_t>(c)];
    const cv::Mat& img = cur.pyramid[static_cast<std::size_t>(fc.level)];
    const int centre = best_cur_sad[static_cast<std::size_t>(r)];
    int sad_at[4];
    const int off[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
    for (int k = 0; k < 4; ++k) {
      extract_patch(img, fc.x + off[k][0], fc.y + off[k][1], shifted);
      sad_at[k] = patch_sad(fr.patch, shifted);
    }
    const double s = static_cast<double>(1 << fc.level);
    const double sx = fc.x + subpixel_offset(sad_at[0], centre, sad_at[1]);
    const double sy = fc.y + subpixel_offset(sad_at[2], centre, sad_at[3]);
    FeatureMatch m;
    m.ref = r;
    m.cur = c;
    m.uv_cur = Eigen::Vector2d(sx * s, sy * s);
    m.sad = centre;
    out.push_back(m);
  }
}

}  // namespace legato::vo
