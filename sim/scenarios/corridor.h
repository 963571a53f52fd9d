// MetaDrive 0.2.5's straight two-way blocks, shared by the Tollgate and the Bottleneck:
// the FirstPGBlock, Merge and Split (component/pgblock/bottleneck.py) and TollGate, in this
// simulator's frame (MetaDrive's mirrored: x, -y).
//
// Eastbound roads run along +x with lane 0 at y = 0 and lane k at y = -k w (lanes grow to
// the right). The westbound roads are MetaDrive's negative roads: every eastbound road
// mirrored about the centre line y = w / 2 and reversed, so both directions meet the toll
// block at the same x and lane 0 of either direction is next to the centre line.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sim/road_network.h"
#include "sim/scenario.h"

namespace copo::sim {

// MetaDrive's line types of one lane, [left, right]: "-" none, "B" broken white, "C"
// continuous white, "S" continuous white with a sidewalk (MetaDrive's SIDE), "Cy"
// continuous yellow, "By" broken yellow. E.g. {"Cy", "B"}.
using LaneLines = std::pair<const char*, const char*>;

// Sets a lane's lines and sidewalks from their codes.
void SetLines(LaneSpec* spec, LaneLines lines);

class TwoWayCorridor {
 public:
  explicit TwoWayCorridor(RoadNetwork* net) : net_(net) {}

  // Adds the eastbound road `from` -> `to` (node names; nodes are made on first use) and
  // its westbound negative. Returns {eastbound id, westbound id}.
  std::pair<int, int> Add(const std::string& from, const std::string& to, const std::string& name,
                          const std::vector<LaneSpec>& eastbound_lanes);

 private:
  int EastNode(const std::string& name);
  int WestNode(const std::string& name);
  RoadNetwork* net_;
  std::map<std::string, int> east_nodes_, west_nodes_;
};

// n parallel straight eastbound lanes from x0 to x1 (lane k at y = -k w) with the given
// lines per lane.
std::vector<LaneSpec> StraightLanes(double x0, double x1, const std::vector<LaneLines>& lines);

// MetaDrive's wave lane (create_pg_block_utils.py create_wave_lanes): one lane that moves
// `shift` metres sideways (positive: to the right, -y) between x0 and x1 as two opposite
// tangent arcs, starting at y = y0 heading east. Returns the two arcs, each one lane.
std::pair<LaneSpec, LaneSpec> WaveLane(double x0, double x1, double y0, double shift,
                                       LaneLines lines);

// MetaDrive's order of a corridor's bodies (sim/lane_surfaces.h), appended to `order` by
// road names (an eastbound road "<name>_eb", its westbound "<name>_wb"; waves
// "<prefix><k>a" and "<prefix><k>b", k = 1 .. waves): the block graphs' insertion order of
// FirstPGBlock (entrance, entry), Split and Merge (bottleneck.py; `straight` is the taper
// road, `socket` the road after it) and TollGate.
void FirstBlockOrder(const RoadNetwork& net, std::vector<int>* order);
void SplitOrder(const RoadNetwork& net, const std::string& straight, const std::string& socket,
                const std::string& wave_prefix, int waves, std::vector<int>* order);
void MergeOrder(const RoadNetwork& net, const std::string& straight, const std::string& socket,
                const std::string& wave_prefix, int waves, std::vector<int>* order);

// The two spawn roads of a two-way corridor: eastbound on `entry_east` to the far end
// `exit_east`, westbound on the negative of the exit to the negative of the entry.
std::vector<SpawnRoad> CorridorSpawns(std::pair<int, int> entry, std::pair<int, int> exit,
                                      int slots_per_lane);

}  // namespace copo::sim
