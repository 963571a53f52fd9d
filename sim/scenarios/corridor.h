// A straight two-way road along +x made of sections whose lane count may change along
// them (tapers). Shared by the Tollgate and the Bottleneck (SPEC 1.4).
#pragma once

#include <string>
#include <vector>

#include "sim/road_network.h"

namespace copo::sim {

struct CorridorSection {
  std::string name;
  double length = 0;
  // Lanes per direction at the section's west end (smaller x) and at its east end; they
  // differ for a taper.
  int lanes_west = 1;
  int lanes_east = 1;
  LineType center = LineType::kContinuousYellow;
  LineType separator = LineType::kBrokenWhite;
};

// Road ids in driving order: eastbound[i] covers sections[i], westbound[i] covers
// sections[n - 1 - i].
struct Corridor {
  std::vector<int> eastbound, westbound;
};

// Lays `sections` one after another from x = 0: eastbound lanes on y < 0, westbound lanes
// the mirror image on y > 0. Outer edges are continuous white with a curb. A taper lane i is
// a straight lane between the centres of lane min(i, n - 1) of each end (n: that end's lane
// count), so the extra lanes of the wide end fan out from the narrow end's outer lane; a
// slanted lane runs on past the wide end by half its width times its slope, so that the
// lanes cover the taper to the wide end's cross section without gaps.
Corridor BuildCorridor(RoadNetwork* net, const std::vector<CorridorSection>& sections);

}  // namespace copo::sim
