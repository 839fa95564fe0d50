// A loss term in passes, so that one evaluation runs every term's frame pass in a single
// parallel loop and every term's gather in the next (two loops for all the terms, instead of
// one or two per term: on short clips each loop's start and join cost as much as its work).
//
// prepare (serial) sizes the term's scratch and returns its number of frame indices n (0: the
// term is 0 and runs no pass). frame(t), t < n, returns index t's share of the unweighted value
// and, when adjoints is not null, adds weight * its gradient to entries that index t alone
// writes, or leaves coefficients in the scratch; gather(t), for every frame t, adds frame t's
// share of those coefficients (null: the term leaves none). A term that writes an entry in its
// gather never writes it in its frame pass, so the additions to each entry come in term order
// however the passes are grouped, and do not depend on threads.
#pragma once

#include "optim/term_context.h"

namespace motionopt {

struct FramedTerm {
  int (*prepare)(const TermInputs& in, TermScratch& scratch, bool gradient);
  double (*frame)(const TermInputs& in, double weight, TermScratch& scratch, TermAdjoints* adjoints,
                  int t);
  void (*gather)(const TermInputs& in, const TermScratch& scratch, TermAdjoints& adjoints, int t);
  double (*work)(const TermInputs& in);  // rough flops of one frame index, for loop grains
};

// The whole term, its passes each a parallel loop of their own: the unweighted value (the
// frame sums in index order), and weight * gradient added to adjoints when not null.
double run_term(const FramedTerm& term, const TermInputs& in, double weight, TermScratch& scratch,
                TermAdjoints* adjoints);

}  // namespace motionopt
