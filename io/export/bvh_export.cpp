#include "io/export/bvh_export.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"

namespace motionopt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegrees = 180.0 / kPi;

// World-axis change applied to everything written (identity for kZUp).
Mat3 axis_change(BvhAxes axes) {
  if (axes == BvhAxes::kZUp) return Mat3::Identity();
  Mat3 c;
  c << 1, 0, 0,  //
      0, 0, 1,   //
      0, -1, 0;  // (x, y, z) -> (x, z, -y): -90 deg about X
  return c;
}

class BvhWriter {
 public:
  BvhWriter(const Model& model, const BvhExportOptions& options)
      : model_(model), options_(options), c_(axis_change(options.axes)), children_(model.num_bodies()) {
    for (int b = 1; b < model.num_bodies(); ++b) children_[model.body(b).parent].push_back(b);
    out_ << std::setprecision(options.precision);
  }

  std::string write(const MotionFrames& motion) {
    out_ << "HIERARCHY\n";
    write_joint(0, 0);
    const int frames = motion.num_frames();
    out_ << "MOTION\nFrames: " << frames << "\nFrame Time: " << 1.0 / motion.fps << "\n";
    std::vector<Vec3> previous(model_.num_bodies(), Vec3::Zero());
    for (int t = 0; t < frames; ++t) {
      const Vec3 root = c_ * motion.root_pos[t] * options_.scale;
      out_ << root.x() << ' ' << root.y() << ' ' << root.z();
      for (int b : order_) {
        const Quat local = b == 0 ? motion.root_rot[t]
                                  : model_.body(b).local_rot * motion.joint_rot[t][b - 1];
        const Mat3 r = c_ * local.normalized().toRotationMatrix() * c_.transpose();
        Vec3 xyz = euler_zyx_from_rotation(r);
        if (t > 0) {
          for (int k = 0; k < 3; ++k) {
            xyz[k] += 2.0 * kPi * std::round((previous[b][k] - xyz[k]) / (2.0 * kPi));
          }
        }
        previous[b] = xyz;
        out_ << ' ' << xyz.z() * kDegrees << ' ' << xyz.y() * kDegrees << ' '
             << xyz.x() * kDegrees;
      }
      out_ << '\n';
    }
    return out_.str();
  }

 private:
  void write_joint(int b, int depth) {
    const std::string indent(2 * depth, ' ');
    const Body& body = model_.body(b);
    order_.push_back(b);
    out_ << indent << (b == 0 ? "ROOT " : "JOINT ") << body.name << "\n" << indent << "{\n";
    write_offset(b == 0 ? Vec3::Zero() : body.local_pos, depth + 1);
    out_ << indent << "  CHANNELS "
         << (b == 0 ? "6 Xposition Yposition Zposition Zrotation Yrotation Xrotation"
                    : "3 Zrotation Yrotation Xrotation")
         << "\n";
    for (int child : children_[b]) write_joint(child, depth + 1);
    if (children_[b].empty()) {
      out_ << indent << "  End Site\n" << indent << "  {\n";
      write_offset(body.geoms.empty() ? Vec3::Zero() : body.geoms[0].pos, depth + 2);
      out_ << indent << "  }\n";
    }
    out_ << indent << "}\n";
  }

  void write_offset(const Vec3& offset, int depth) {
    const Vec3 v = c_ * offset * options_.scale;
    out_ << std::string(2 * depth, ' ') << "OFFSET " << v.x() << ' ' << v.y() << ' ' << v.z()
         << "\n";
  }

  const Model& model_;
  const BvhExportOptions& options_;
  const Mat3 c_;
  std::vector<std::vector<int>> children_;
  std::vector<int> order_;  // bodies in the order their channels appear
  std::ostringstream out_;
};

}  // namespace

Vec3 euler_zyx_from_rotation(const Mat3& r) {
  // R = Rz(z) Ry(y) Rx(x): first column (cy cz, cy sz, -sy). z comes from it, and x from
  // Rz(z)^T R = Ry Rx, whose row 1 is (0, cos x, -sin x): x stays exact where z is
  // ill-defined (|y| near 90 deg), so the product reproduces R near gimbal lock too.
  const double cy = std::hypot(r(0, 0), r(1, 0));
  const double y = std::atan2(-r(2, 0), cy);
  const double z = std::atan2(r(1, 0), r(0, 0));
  const double cz = std::cos(z), sz = std::sin(z);
  const double x = std::atan2(sz * r(0, 2) - cz * r(1, 2), cz * r(1, 1) - sz * r(0, 1));
  return Vec3(x, y, z);
}

Mat3 rotation_from_euler_zyx(const Vec3& xyz) {
  return (Eigen::AngleAxisd(xyz.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(xyz.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(xyz.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

std::string bvh_text(const Model& model, const MotionFrames& motion,
                     const BvhExportOptions& options) {
  validate_motion(model, motion, "bvh export");
  if (!(motion.fps > 0.0)) {
    throw std::invalid_argument("bvh export: fps must be positive, got " +
                                std::to_string(motion.fps));
  }
  return BvhWriter(model, options).write(motion);
}

void write_bvh_file(const std::string& path, const Model& model, const MotionFrames& motion,
                    const BvhExportOptions& options) {
  write_file_atomically(path, bvh_text(model, motion, options));
}

}  // namespace motionopt
