#include "experiments/app/contact_options.h"

namespace motionopt {

ContactModelOptions contact_model_options(const Config& config) {
  ContactModelOptions options;
  options.model = contact_model_from_name(config.contact_model);
  options.blend_frames = config.plant_blend_frames;
  options.target = plant_target_from_name(config.plant_target);
  options.huber_scale = config.plant_huber_scale;
  return options;
}

ContactCleanupOptions contact_cleanup_options(const Config& config) {
  ContactCleanupOptions options;
  options.fill_gaps = config.contact_gap_fill;
  options.min_contact_run = config.min_contact_run;
  return options;
}

ContactCleanupReport clean_motion_contacts(const Config& config, MotionFrames& motion) {
  return clean_contact_labels(motion.contacts, contact_cleanup_options(config));
}

nlohmann::json to_json(const ContactCleanupReport& report, const Model& model, int columns) {
  nlohmann::json changes = nlohmann::json::array();
  const std::vector<int>& contact_bodies = model.contact_body_indices();
  for (const ContactLabelChange& c : report.changes) {
    int body = c.column;
    if (columns != model.num_bodies() && c.column < static_cast<int>(contact_bodies.size()))
      body = contact_bodies[c.column];
    changes.push_back({{"body", body < model.num_bodies() ? model.body(body).name : "?"},
                       {"first_frame", c.first},
                       {"last_frame", c.last},
                       {"action", c.filled ? "filled" : "dropped"}});
  }
  return {{"gaps_filled", report.gaps_filled},
          {"frames_filled", report.frames_filled},
          {"runs_dropped", report.runs_dropped},
          {"frames_dropped", report.frames_dropped},
          {"changes", changes}};
}

}  // namespace motionopt
