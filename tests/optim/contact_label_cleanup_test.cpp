// Flickering labels: one-frame gaps filled, one-frame contacts dropped, reported.
#include "optim/contact_label_cleanup.h"

#include <gtest/gtest.h>

namespace motionopt {
namespace {

std::vector<std::vector<double>> column(const std::vector<double>& v) {
  std::vector<std::vector<double>> out;
  for (double x : v) out.push_back({x, 0.0});
  return out;
}

std::vector<double> first_column(const std::vector<std::vector<double>>& c) {
  std::vector<double> out;
  for (const auto& row : c) out.push_back(row[0]);
  return out;
}

TEST(ContactLabelCleanup, FillsGapsThenDropsShortRuns) {
  //                         0  1  2  3    4  5  6  7  8  9  10
  auto c = column({1, 1, 0, 1, 0.9, 0, 0, 1, 0, 0, 1});
  ContactCleanupOptions o;
  o.fill_gaps = 1;
  o.min_contact_run = 2;
  const ContactCleanupReport r = clean_contact_labels(c, o);
  // Gap at 2 filled (min(1, 1) = 1); gap 5..6 is two frames: kept; 7 and 10 alone: dropped.
  EXPECT_EQ(first_column(c), (std::vector<double>{1, 1, 1, 1, 0.9, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(r.gaps_filled, 1);
  EXPECT_EQ(r.frames_filled, 1);
  EXPECT_EQ(r.runs_dropped, 2);
  EXPECT_EQ(r.frames_dropped, 2);
  ASSERT_EQ(r.changes.size(), 3u);
  EXPECT_TRUE(r.changes[0].filled);
  EXPECT_EQ(r.changes[0].first, 2);
  EXPECT_FALSE(r.changes[1].filled);
  EXPECT_EQ(r.changes[1].first, 7);
  EXPECT_EQ(r.changes[2].last, 10);
  for (const auto& row : c) EXPECT_EQ(row[1], 0.0);  // the empty column stays empty
}

TEST(ContactLabelCleanup, DefaultsChangeNothing) {
  auto c = column({1, 0, 1, 0, 1});
  const auto before = c;
  const ContactCleanupReport r = clean_contact_labels(c, {});
  EXPECT_EQ(c, before);
  EXPECT_TRUE(r.changes.empty());
}

TEST(ContactLabelCleanup, AGapFillTakesTheSmallerLabel) {
  auto c = column({0.7, 0.2, 0.2, 0.95});
  ContactCleanupOptions o;
  o.fill_gaps = 2;
  clean_contact_labels(c, o);
  EXPECT_EQ(first_column(c), (std::vector<double>{0.7, 0.7, 0.7, 0.95}));
}

}  // namespace
}  // namespace motionopt
