// The deadlock-repair bookkeeping of the growing (Section 10.2, "Repairing Deadlocks"):
// repair counts per place, their restart when Z is grown again from the first panel, and the
// queue order of the re-filled places.
#include <gtest/gtest.h>

#include "../../src/zome_panel/src/grow_internal.h"

namespace facet::zome_panel {
namespace {

TEST(RepairPlaces, CountsPerPlaceAndStartsOverWithZ) {
  RepairPlaces places(1, 0, 0);
  const std::array<double, 3> p{0.5, 0.5, 0.5}, near{1.0, 0.7, 0.2}, far{40, 0, 0};
  EXPECT_EQ(places.count(p), 1);
  EXPECT_EQ(places.count(near), 2);  // the same cell of 2 b2
  EXPECT_EQ(places.count(far), 1);
  EXPECT_EQ(places.count(p), 3);
  places.restart();  // Z deleted and grown again: the place is not given up at its next repair
  EXPECT_EQ(places.count(p), 1);
  EXPECT_EQ(places.count(far), 1);
}

TEST(RepairStep, RepeatsForbidMoreRingsBeforeTheRadiusGrows) {
  PanelOptions o;
  o.repair_tabu = 0;  // the radius grows at every repair, the segment's panels only
  for (int k = 1; k <= 4; ++k) {
    EXPECT_EQ(repair_step(k, o).rings, 0);
    EXPECT_EQ(repair_step(k, o).radius_steps, k);
  }
  o.repair_tabu = 2;  // repairs 2 and 3 in a place keep radius 1 and forbid one more ring each
  const std::array<std::pair<int, int>, 5> expected{{{0, 1}, {1, 1}, {2, 1}, {2, 2}, {2, 3}}};
  for (int k = 1; k <= 5; ++k) {
    EXPECT_EQ(repair_step(k, o).rings, expected[k - 1].first) << k;
    EXPECT_EQ(repair_step(k, o).radius_steps, expected[k - 1].second) << k;
  }
  // The tabu repeats do not count towards the places' limit: given up after 4 + 2 repairs.
  EXPECT_FALSE(repair_step(6, o).give_up);
  EXPECT_TRUE(repair_step(7, o).give_up);
  o.repair_tabu = 0;
  EXPECT_FALSE(repair_step(o.max_repairs_per_place, o).give_up);
  EXPECT_TRUE(repair_step(o.max_repairs_per_place + 1, o).give_up);
  o.repair_tabu = 2;
  o.repair_radius_steps = 2;  // caps the radius, not the rings
  EXPECT_EQ(repair_step(5, o).radius_steps, 2);
  EXPECT_EQ(repair_step(5, o).rings, 2);
}

TEST(RepairPlaces, PriorityIsArrivalTimeUnlessReordered) {
  const std::array<double, 3> c{0, 0, 0}, in{1, 0, 0}, out{5, 0, 0};
  RepairPlaces plain(1, 0, 0);
  plain.refill(c, 2, 0.1, 1);
  EXPECT_EQ(plain.priority(7, in, 0.3), 0.3);
  // Lead: the nearer to the failed node, the earlier; outside the zone G alone.
  RepairPlaces lead(1, 0, 2);
  lead.refill(c, 2, 0.1, 1);
  EXPECT_NEAR(lead.priority(7, in, 0.3), 0.3 - 2 * 0.1 * 0.5, 1e-15);
  EXPECT_NEAR(lead.priority(7, c, 0.3), 0.3 - 2 * 0.1, 1e-15);
  EXPECT_EQ(lead.priority(7, out, 0.3), 0.3);
  // Shuffle: G + u x 2 x 0.1, u in [0, 1), the same for the same seed, repair and node.
  RepairPlaces a(1, 2, 0), b(1, 2, 0), other(2, 2, 0);
  for (RepairPlaces* r : {&a, &b, &other}) r->refill(c, 2, 0.1, 1);
  int differ = 0;
  for (int id = 0; id < 16; ++id) {
    const double k = a.priority(id, in, 0.3);
    EXPECT_GE(k, 0.3);
    EXPECT_LT(k, 0.3 + 0.2);
    EXPECT_EQ(k, b.priority(id, in, 0.3));
    differ += k != other.priority(id, in, 0.3);
  }
  EXPECT_GT(differ, 8);
}

}  // namespace
}  // namespace facet::zome_panel
