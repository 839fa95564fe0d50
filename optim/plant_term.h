// PLANT (contact_model: plant): during each contact run of a body, its sample points stay
// still in the world. Two targets (ContactModelOptions::target):
//
//   anchor (default) PLANT = sum_t sum_b w_tb (1/n_b) sum_{p of b} rho(|x_tp - a_rp|^2)
//   step             PLANT = sum_{t<T-1} sum_b m_tb (1/n_b) sum_{p of b} rho(|x_{t+1,p} - x_tp|^2)
//
// rho the pseudo-Huber kernel of SLIDING (optim/pseudo_huber.h) at scale k =
// ContactModelOptions::huber_scale, n_b the body's point count (so the weight does not depend
// on how densely a body is sampled). Runs are frames s..e with labels above the contact
// threshold. anchor: w_tb = r c_tb for frames of a run (else 0), with the ramp r = min(1,
// (min(t - s, e - t) + 1) / (blend_frames + 1)), and a_rp the
// run's anchor: the mean of the point's source positions over the run, all of the body's
// anchors moved by one rigid shift that puts their closest point on the terrain surface
// (along the SDF gradient, so walls and vertical faces work like floors). step: m_tb = r
// min(c_tb, c_{t+1,b}) for pairs inside a run (else 0), r = min(1, (min(t - s, e - 1 - t) + 1) /
// (blend_frames + 1)). The ramps let a foot settle into a stance and out of it.
// Anchor is the default by measurement (footskate, bundled example): at equal weight it
// leaves about half the skating of step, whose small residual steps add up over a run.
// (Ramps outside the run instead, fading in before landing and out after lift-off, made the
// example's JERK 5 times higher: they fight the swing.)
// Unlike SLIDING the target is no motion at all, not the source's velocity, so a skating
// source is planted; the linear tail of rho keeps a heel-to-toe roll (a few points moving
// far) affordable.
// Gradient (step): g = 2 m drho/ds (x_{t+1,p} - x_tp) / n_b goes to x_{t+1,p} and -g to x_tp
// (gathered per frame, so results do not depend on threads); (anchor): 2 w drho/ds
// (x_tp - a_rp) / n_b to x_tp.
#pragma once

#include <vector>

#include "geometry/signed_distance.h"
#include "optim/contact_model.h"
#include "optim/framed_term.h"

namespace motionopt {

// m_tb of the step target, (T-1) * B, velocity index major, from contacts c (T * B).
std::vector<double> plant_pair_weights(const std::vector<double>& contacts, int num_frames,
                                       int num_bodies, const ContactModelOptions& options);

// Everything PLANT reads, from the source's contacts (T * B), its forward kinematics and the
// terrain (anchor target only; may be null for the step target).
PlantData make_plant_data(const std::vector<double>& contacts, const BodyStates& source_states,
                          const BodyPointLayout& layout, const SignedDistance* terrain,
                          const ContactModelOptions& options);

// Reads in.source.plant (empty: PLANT is 0).
extern const FramedTerm kPlantTerm;

}  // namespace motionopt
