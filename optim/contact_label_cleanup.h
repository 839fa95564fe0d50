// Flickering contact labels made steady before optimization: short gaps inside a contact run
// are filled, and contact runs that are still too short are dropped. A one-frame gap in a
// stance would let the foot jump for two frame pairs; a one-frame contact in a swing would
// pull the swinging foot down to the ground for one frame. Either is a visible pop.
#pragma once

#include <vector>

namespace motionopt {

struct ContactCleanupOptions {
  // Gaps of at most this many frames between two contact frames of a body are filled with the
  // smaller of the two labels around them. 0: none.
  int fill_gaps = 0;
  // Runs (after filling) shorter than this many frames are set to 0. 1: keep every run.
  int min_contact_run = 1;
  double contact_threshold = 0.5;  // in contact: label > threshold

  bool changes_nothing() const { return fill_gaps <= 0 && min_contact_run <= 1; }
};

// One changed stretch of frames [first, last] of one label column.
struct ContactLabelChange {
  int column = 0;
  int first = 0, last = 0;
  bool filled = false;  // true: a gap filled; false: a run dropped
};

struct ContactCleanupReport {
  int gaps_filled = 0, frames_filled = 0;
  int runs_dropped = 0, frames_dropped = 0;
  std::vector<ContactLabelChange> changes;  // by column, then frame
};

// Cleans `contacts` (T rows of label columns; per body or per contact body alike) in place.
ContactCleanupReport clean_contact_labels(std::vector<std::vector<double>>& contacts,
                                          const ContactCleanupOptions& options);

}  // namespace motionopt
