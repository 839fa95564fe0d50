#include "optim/contact_label_cleanup.h"

#include <algorithm>

namespace motionopt {
namespace {

// Runs [first, last] of frames whose label is above the threshold.
std::vector<std::pair<int, int>> runs_of(const std::vector<std::vector<double>>& contacts, int c,
                                         double threshold) {
  std::vector<std::pair<int, int>> runs;
  const int T = static_cast<int>(contacts.size());
  for (int t = 0; t < T; ++t) {
    if (!(contacts[t][c] > threshold)) continue;
    if (!runs.empty() && runs.back().second == t - 1)
      runs.back().second = t;
    else
      runs.emplace_back(t, t);
  }
  return runs;
}

}  // namespace

ContactCleanupReport clean_contact_labels(std::vector<std::vector<double>>& contacts,
                                          const ContactCleanupOptions& options) {
  ContactCleanupReport report;
  if (contacts.empty() || options.changes_nothing()) return report;
  const int columns = static_cast<int>(contacts.front().size());
  for (int c = 0; c < columns; ++c) {
    if (options.fill_gaps > 0) {
      const auto runs = runs_of(contacts, c, options.contact_threshold);
      for (size_t k = 0; k + 1 < runs.size(); ++k) {
        const int first = runs[k].second + 1, last = runs[k + 1].first - 1;
        if (last - first + 1 > options.fill_gaps) continue;
        const double label = std::min(contacts[first - 1][c], contacts[last + 1][c]);
        for (int t = first; t <= last; ++t) contacts[t][c] = label;
        report.changes.push_back({c, first, last, true});
        ++report.gaps_filled;
        report.frames_filled += last - first + 1;
      }
    }
    if (options.min_contact_run > 1) {
      for (const auto& [first, last] : runs_of(contacts, c, options.contact_threshold)) {
        if (last - first + 1 >= options.min_contact_run) continue;
        for (int t = first; t <= last; ++t) contacts[t][c] = 0.0;
        report.changes.push_back({c, first, last, false});
        ++report.runs_dropped;
        report.frames_dropped += last - first + 1;
      }
    }
  }
  std::stable_sort(report.changes.begin(), report.changes.end(),
                   [](const ContactLabelChange& a, const ContactLabelChange& b) {
                     return a.column != b.column ? a.column < b.column : a.first < b.first;
                   });
  return report;
}

}  // namespace motionopt
