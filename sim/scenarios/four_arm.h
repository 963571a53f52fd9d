// What MetaDrive 0.2.5's two four-arm blocks (InterSection and Roundabout) share after a
// FirstPGBlock: the order in which their lane surfaces enter the physics world, and the
// negative roads common to both. Roads are named "arm<k>_<part>" (sim/scenarios/*.cc).
#pragma once

#include <initializer_list>

#include "sim/scenario.h"

namespace copo::sim {

// Fills map->surface_order (sim/lane_surfaces.h) the way
// _try_plug_into_previous_block / _create_circular_part add bodies: the first block's four
// roads, then for parts p = 0 .. 3 around from `first_arm` the part's `parts` of arm
// first_arm + p, then (p < 3) the exit road of the next arm and its adverse (inbound) road.
// Marks negative (an end node named with '-') the adverse roads and the first block's
// outbound roads; a block's own negative connectors are left to its builder.
void OrderFourArmSurfaces(ScenarioMap* map, int first_arm,
                          std::initializer_list<const char*> parts);

}  // namespace copo::sim
