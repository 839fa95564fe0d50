#include "experiments/app/example_scene_terrain.h"

#include <iomanip>
#include <random>
#include <sstream>

#include "experiments/app/example_scene.h"
#include "experiments/app/example_terrain_config.h"

namespace motionopt {
namespace {

// The heightfield's extent (example_heightfield): x from -1.0 to 6.05, y from -1.5 to 1.55.
constexpr double kEndX = 6.05, kMinY = -1.5, kMaxY = 1.55;
constexpr double kStairStartX = 1.5, kTread = 0.4, kRise = 0.12;
constexpr int kSteps = 3;
constexpr double kBoxBottom = -0.3;  // through the floor

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

}  // namespace

std::string example_scene_terrain_xml() {
  std::ostringstream x;
  x << std::setprecision(10);
  x << "<!-- motionopt example: the stairs walk's scene terrain (generated) -->\n"
    << "<mujoco model=\"example scene\">\n  <compiler angle=\"degree\"/>\n"
    << "  <default>\n    <default class=\"step\"><geom type=\"box\" rgba=\"0.8 0.7 0.5 "
       "1\"/></default>\n"
    << "    <default class=\"rubble\"><geom type=\"box\" rgba=\"0.5 0.5 0.5 1\"/></default>\n"
    << "  </default>\n  <worldbody>\n"
    << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\"/>\n";
  for (int k = 1; k <= kSteps; ++k) {  // step k runs from its edge to the platform's end
    const double x0 = kStairStartX + kTread * (k - 1), top = kRise * k;
    x << "    <geom name=\"step" << k << "\" class=\"step\" pos=\"" << 0.5 * (x0 + kEndX) << " "
      << 0.5 * (kMinY + kMaxY) << " " << 0.5 * (top + kBoxBottom) << "\" size=\""
      << 0.5 * (kEndX - x0) << " " << 0.5 * (kMaxY - kMinY) << " " << 0.5 * (top - kBoxBottom)
      << "\"/>\n";
  }
  std::mt19937_64 rng(7);
  const char* types[] = {"box", "sphere", "capsule", "cylinder", "ellipsoid"};
  for (int i = 0; i < 30; ++i) {  // rubble beside the path
    const std::string type = types[i % 5];
    x << "    <geom name=\"rubble" << i << "\" class=\"rubble\" type=\"" << type << "\" pos=\""
      << uniform(rng, 0.0, 3.0) << " " << uniform(rng, 2.0, 3.5) << " " << uniform(rng, -0.1, 0.15)
      << "\" size=\"" << uniform(rng, 0.08, 0.25) << " " << uniform(rng, 0.08, 0.25) << " "
      << uniform(rng, 0.05, 0.2) << "\" euler=\"" << uniform(rng, -40, 40) << " "
      << uniform(rng, -40, 40) << " " << uniform(rng, 0, 180) << "\"/>\n";
  }
  x << "    <geom name=\"ramp\" type=\"box\" pos=\"2 -2.6 0.2\" size=\"1.5 0.6 0.05\" "
       "euler=\"0 -10 0\"/>\n"
    << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

std::string example_scene_config() {
  return example_terrain_config("scene",
                                "the same walk on an MJCF scene terrain (stairs of overlapping\n"
                                "# boxes, a rubble patch, a ramp), signed exactly by the "
                                "primitives backend.",
                                "scene_terrain.xml", "primitives");
}

}  // namespace motionopt
