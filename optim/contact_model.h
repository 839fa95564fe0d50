// Which contact model the terrain-contact loss uses for bodies in contact.
//
// kParc (PARC, the default): SLIDING keeps each contact body's velocity equal to the
// source's (SPEC term 7), so a source that skates keeps skating.
// kPlant: SLIDING is off and PLANT (optim/plant_term.h) holds the contact points of each
// labelled contact run still in the world.
#pragma once

#include <string>

namespace motionopt {

enum class ContactModel { kParc, kPlant };

// What PLANT holds still: each point's step between consecutive frames of a run, or its
// distance to the run's anchor (the point's mean source position, the body moved rigidly so
// that its closest point lies on the terrain surface).
enum class PlantTarget { kStep, kAnchor };

struct ContactModelOptions {
  ContactModel model = ContactModel::kParc;
  // PLANT's weight ramps up over this many frame pairs at the start of a run and down over
  // as many at its end, so a landing foot slows down instead of stopping dead (no pop).
  int blend_frames = 2;
  PlantTarget target = PlantTarget::kAnchor;
  // Scale k of PLANT's pseudo-Huber kernel, m: quadratic below k, linear (|x|) above.
  double huber_scale = 0.03;
  // A frame is in contact when its label is above this (the metrics' threshold).
  double contact_threshold = 0.5;

  // Empty when valid, else why not.
  std::string invalid_reason() const;
};

// "parc" / "plant"; throws std::invalid_argument for anything else.
ContactModel contact_model_from_name(const std::string& name);
const char* contact_model_name(ContactModel model);
// "step" / "anchor"; throws std::invalid_argument for anything else.
PlantTarget plant_target_from_name(const std::string& name);

}  // namespace motionopt
