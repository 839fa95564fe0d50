#include "optim/resolved_constraints.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace motionopt {

ResolvedConstraints resolve_body_constraints(const Model& model, const BodyConstraints& constraints,
                                             const BodyPointLayout& layout, int num_frames) {
  const int B = model.num_bodies();
  if (!constraints.empty() && static_cast<int>(constraints.size()) != B) {
    throw std::invalid_argument("body constraints: " + std::to_string(constraints.size()) +
                                " lists given, expected one per body (" + std::to_string(B) + ")");
  }
  ResolvedConstraints out;
  out.sliding_mask.assign(static_cast<size_t>(std::max(0, num_frames - 1)) * B, 0);
  for (int b = 0; b < static_cast<int>(constraints.size()); ++b) {
    if (constraints[b].empty()) continue;
    bool dropped = false;
    for (const BodyConstraint& c : constraints[b]) {
      ResolvedConstraint r;
      r.body = b;
      r.point = c.point;
      // Python slicing [s : e + 1] clips to the motion.
      r.start_frame = std::max(0, c.start_frame);
      r.end_frame = std::min(num_frames - 1, c.end_frame);
      const std::vector<Geom>& geoms = model.body(b).geoms;
      if (!c.sole_points.empty()) {
        if (c.sole_targets.size() != c.sole_points.size())
          throw std::invalid_argument("body constraints: body " + model.body(b).name + ": " +
                                      std::to_string(c.sole_points.size()) + " sole points but " +
                                      std::to_string(c.sole_targets.size()) + " targets");
        r.kind = ResolvedConstraint::Kind::kSole;
        r.radius = c.sole_radius;
        for (int i : c.sole_points) {
          if (i < 0 || i >= layout.count(b))
            throw std::invalid_argument("body constraints: body " + model.body(b).name +
                                        ": sole point " + std::to_string(i) + " of " +
                                        std::to_string(layout.count(b)) + " sample points");
          r.sole_layout_points.push_back(layout.body_offset[b] + i);
        }
        r.sole_targets = c.sole_targets;
      } else if (geoms.empty()) {
        dropped = true;
        continue;
      } else if (geoms[0].type == GeomType::kSphere) {
        const Geom& geom = geoms[0];
        r.kind = ResolvedConstraint::Kind::kSphere;
        r.radius = geom.size[0];
        r.offset = geom.pos;
      } else if (geoms[0].type == GeomType::kBox) {
        r.kind = ResolvedConstraint::Kind::kBox;
        r.radius = kBoxRadiusScale * geoms[0].size.norm();
        r.num_sole_points = std::min(kBoxSolePoints, layout.count(b));
      } else {
        dropped = true;
        continue;  // PARC ignores it, and it does not mask sliding
      }
      for (int t = r.start_frame; t <= std::min(r.end_frame, num_frames - 2); ++t) {
        out.sliding_mask[static_cast<size_t>(t) * B + b] = 1;
      }
      out.entries.push_back(r);
    }
    if (dropped) out.unruled_bodies.push_back(b);
  }
  out.frame_begin.assign(static_cast<size_t>(num_frames) + 1, 0);
  for (const ResolvedConstraint& r : out.entries)
    for (int t = r.start_frame; t <= r.end_frame; ++t) ++out.frame_begin[t + 1];
  for (int t = 0; t < num_frames; ++t) out.frame_begin[t + 1] += out.frame_begin[t];
  out.by_frame.resize(out.frame_begin[num_frames]);
  std::vector<int> fill(out.frame_begin.begin(), out.frame_begin.end() - 1);
  for (int k = 0; k < static_cast<int>(out.entries.size()); ++k)
    for (int t = out.entries[k].start_frame; t <= out.entries[k].end_frame; ++t)
      out.by_frame[fill[t]++] = k;
  return out;
}

}  // namespace motionopt
