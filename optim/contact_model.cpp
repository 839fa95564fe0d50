#include "optim/contact_model.h"

#include <cmath>
#include <stdexcept>

namespace motionopt {

std::string ContactModelOptions::invalid_reason() const {
  if (blend_frames < 0)
    return "contact model: blend_frames = " + std::to_string(blend_frames) + ", expected >= 0";
  if (!(contact_threshold >= 0.0 && contact_threshold < 1.0))
    return "contact model: contact_threshold = " + std::to_string(contact_threshold) +
           ", expected a value in [0, 1)";
  if (!(huber_scale > 0.0 && std::isfinite(huber_scale)))
    return "contact model: huber_scale = " + std::to_string(huber_scale) +
           ", expected a finite value > 0";
  return {};
}

PlantTarget plant_target_from_name(const std::string& name) {
  if (name == "step") return PlantTarget::kStep;
  if (name == "anchor") return PlantTarget::kAnchor;
  throw std::invalid_argument("plant target: unknown '" + name + "' (expected step or anchor)");
}

ContactModel contact_model_from_name(const std::string& name) {
  if (name == "parc") return ContactModel::kParc;
  if (name == "plant") return ContactModel::kPlant;
  throw std::invalid_argument("contact model: unknown '" + name + "' (expected parc or plant)");
}

const char* contact_model_name(ContactModel model) {
  return model == ContactModel::kPlant ? "plant" : "parc";
}

}  // namespace motionopt
