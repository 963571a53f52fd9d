// A straight two-way road along +x made of sections whose lane count may change along
// them (tapers). Shared by the Tollgate and the Bottleneck (SPEC 1.4).
#pragma once

#include <string>
#include <vector>

#include "sim/road_network.h"

namespace copo::sim {

// One stretch of road, in driving order.
struct CorridorSection {
  std::string name;
  double length = 0;
  // Lanes per direction where a car enters the section and where it leaves it; they differ
  // for a taper.
  int lanes_in = 1;
  int lanes_out = 1;
  LineType center = LineType::kContinuousYellow;
  LineType separator = LineType::kBrokenWhite;
};

// Road ids in driving order: eastbound[i] and westbound[i] both cover sections[i].
struct Corridor {
  std::vector<int> eastbound, westbound;
};

// Lays `sections` one after another for each direction, so that both meet them in the same
// order: eastbound from x = 0 on y < 0, westbound from the far end on y > 0 (the eastbound
// half turned by 180 degrees about the corridor's middle). Outer edges are continuous white
// with a curb. A taper lane i is a straight lane between the centres of lane min(i, n - 1)
// at each end (n: that end's lane count), so the extra lanes of the wide end fan out from
// the narrow end's outer lane; a slanted lane runs on past the wide end by half its width
// times its slope, so that the lanes cover the taper up to the wide end without gaps.
Corridor BuildCorridor(RoadNetwork* net, const std::vector<CorridorSection>& sections);

}  // namespace copo::sim
