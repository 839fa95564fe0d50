#include "optim/body_point_layout.h"

#include <stdexcept>
#include <string>

namespace motionopt {

BodyPointLayout make_body_point_layout(const BodyPoints& points, int num_bodies) {
  if (static_cast<int>(points.size()) != num_bodies) {
    throw std::invalid_argument("body points: " + std::to_string(points.size()) +
                                " lists given, expected one per body (" +
                                std::to_string(num_bodies) + ")");
  }
  BodyPointLayout layout;
  layout.body_offset.push_back(0);
  for (int b = 0; b < num_bodies; ++b) {
    for (const Vec3& q : points[b]) {
      layout.local.push_back(q);
      layout.point_body.push_back(b);
    }
    layout.body_offset.push_back(static_cast<int>(layout.local.size()));
  }
  return layout;
}

}  // namespace motionopt
