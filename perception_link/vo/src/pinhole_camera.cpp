#include "legato/vo/pinhole_camera.hpp"

namespace legato::vo {

PinholeCamera PinholeCamera::at_level(int l) const {
  // cv::pyrDown maps pixel centre x of level l to (x + 0.5) / 2 - 0.5 of level l + 1.
  PinholeCamera c = *this;
  for (int i = 0; i < l; ++i) {
    c.width = (c.width + 1) / 2;
    c.height = (c.height + 1) / 2;
    c.fx *= 0.5;
    c.fy *= 0.5;
    c.cx = (c.cx + 0.5) * 0.5 - 0.5;
    c.cy = (c.cy + 0.5) * 0.5 - 0.5;
  }
  return c;
}

}  // namespace legato::vo
