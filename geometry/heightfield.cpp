#include "geometry/heightfield.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace motionopt {

void Heightfield::validate(const char* what) const {
  const std::string name = what ? what : "heightfield";
  if (nx <= 0 || ny <= 0) {
    throw std::invalid_argument(name + ": heightfield size must be positive, got nx=" +
                                std::to_string(nx) + " ny=" + std::to_string(ny));
  }
  if (!(dx > 0.0) || !std::isfinite(dx)) {
    throw std::invalid_argument(name + ": heightfield dx must be a positive number, got " +
                                std::to_string(dx));
  }
  if (!min_point.allFinite()) {
    throw std::invalid_argument(name + ": heightfield min_point must be finite");
  }
  const size_t cells = static_cast<size_t>(nx) * static_cast<size_t>(ny);
  if (heights.size() != cells) {
    throw std::invalid_argument(name + ": heightfield heights holds " +
                                std::to_string(heights.size()) +
                                " values, expected nx*ny=" + std::to_string(cells));
  }
  for (size_t k = 0; k < cells; ++k) {
    if (!std::isfinite(heights[k])) {
      throw std::invalid_argument(name + ": heightfield height of cell (" + std::to_string(k / ny) +
                                  ", " + std::to_string(k % ny) + ") is not finite");
    }
  }
  if (!maxmin.empty() && maxmin.size() != 2 * cells) {
    throw std::invalid_argument(
        name + ": heightfield maxmin holds " + std::to_string(maxmin.size()) +
        " values, expected 2*nx*ny=" + std::to_string(2 * cells) + " or none");
  }
}

}  // namespace motionopt
