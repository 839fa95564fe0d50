#include "io/export/motion_report.h"

#include <optional>
#include <stdexcept>

#include "io/export/loss_log.h"
#include "io/export/viewer_page.h"

namespace motionopt {

std::string write_motion_report(const std::string& out_path, const MotionReport& report) {
  if (find_viewer_bundle().empty()) throw std::runtime_error(viewer_bundle_missing_message());
  if (report.input == nullptr) throw std::invalid_argument("motion report: no input motion");
  std::optional<LossLog> loss;
  if (!report.loss_log_path.empty()) loss = read_loss_log(report.loss_log_path);
  ViewerInputs inputs;
  inputs.model = report.model;
  inputs.motions.push_back({report.input_label, report.input, ""});
  if (report.optimized != nullptr) {
    inputs.motions.push_back({report.optimized_label, report.optimized, ""});
  }
  inputs.terrain = report.terrain;
  inputs.sdf = report.sdf;
  inputs.loss = loss ? &*loss : nullptr;
  inputs.title = report.title;
  return write_viewer_page(out_path, inputs);
}

}  // namespace motionopt
