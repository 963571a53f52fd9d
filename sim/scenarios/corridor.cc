#include "sim/scenarios/corridor.h"

#include <cmath>
#include <cstring>

namespace copo::sim {
namespace {

constexpr double kCentreLineY = kLaneWidth / 2;  // between eastbound and westbound lane 0

LineType LineOf(const char* code) {
  if (std::strcmp(code, "B") == 0) return LineType::kBrokenWhite;
  if (std::strcmp(code, "C") == 0 || std::strcmp(code, "S") == 0) return LineType::kContinuousWhite;
  if (std::strcmp(code, "Cy") == 0) return LineType::kContinuousYellow;
  if (std::strcmp(code, "By") == 0) return LineType::kBrokenYellow;
  return LineType::kNone;
}

// MetaDrive's negative lane: mirrored about the centre line and reversed. Mirroring swaps
// left and right and reversing swaps them back, so the lines keep their sides.
LaneSpec Negative(const LaneSpec& east) {
  auto mirror = [](Vec2 p) { return Vec2{p.x, 2 * kCentreLineY - p.y}; };
  LaneSpec west = east;
  const LaneShape& sh = east.shape;
  if (sh.is_arc()) {
    const Vec2 c = mirror(sh.center());
    west.shape = LaneShape::Arc(c, sh.radius(), -(sh.start_angle() + sh.sweep()), sh.sweep());
  } else {
    west.shape = LaneShape::Straight(mirror(sh.end()), mirror(sh.start()));
  }
  return west;
}

}  // namespace

void SetLines(LaneSpec* spec, LaneLines lines) {
  spec->left = LineOf(lines.first);
  spec->right = LineOf(lines.second);
  spec->curb_left = std::strcmp(lines.first, "S") == 0;
  spec->curb_right = std::strcmp(lines.second, "S") == 0;
}

int TwoWayCorridor::EastNode(const std::string& name) {
  auto [it, fresh] = east_nodes_.try_emplace(name, -1);
  if (fresh) it->second = net_->AddNode();
  return it->second;
}

int TwoWayCorridor::WestNode(const std::string& name) {
  auto [it, fresh] = west_nodes_.try_emplace(name, -1);
  if (fresh) it->second = net_->AddNode();
  return it->second;
}

std::pair<int, int> TwoWayCorridor::Add(const std::string& from, const std::string& to,
                                        const std::string& name,
                                        const std::vector<LaneSpec>& eastbound_lanes) {
  std::vector<LaneSpec> west;
  for (const LaneSpec& l : eastbound_lanes) west.push_back(Negative(l));
  const int e = net_->AddRoad(EastNode(from), EastNode(to), name + "_eb", eastbound_lanes);
  const int w = net_->AddRoad(WestNode(to), WestNode(from), name + "_wb", west);
  net_->mutable_road(w).negative = true;  // its end node is a "-" node in MetaDrive
  return {e, w};
}

namespace {
void Push(const RoadNetwork& net, const std::string& name, std::vector<int>* order) {
  order->push_back(net.RoadByName(name));
}
}  // namespace

void FirstBlockOrder(const RoadNetwork& net, std::vector<int>* order) {
  // first_block.py: (>, >>), its adverse (->>, ->), (>>, >>>), its adverse.
  for (const char* name : {"entrance_eb", "entrance_wb", "entry_eb", "entry_wb"})
    Push(net, name, order);
}

void SplitOrder(const RoadNetwork& net, const std::string& straight, const std::string& socket,
                const std::string& wave, int waves, std::vector<int>* order) {
  // Split._try_plug_into_previous_block: the graph's keys in insertion order are the start
  // (taper, then every wave's first arc), the taper's adverse start (taper back, then the
  // westbound waves' first arcs, added last), each eastbound wave's middle, the socket
  // road, its adverse, and each westbound wave's middle.
  Push(net, straight + "_eb", order);
  for (int k = 1; k <= waves; ++k) Push(net, wave + std::to_string(k) + "a_eb", order);
  Push(net, straight + "_wb", order);
  for (int k = 1; k <= waves; ++k) Push(net, wave + std::to_string(k) + "b_wb", order);
  for (int k = 1; k <= waves; ++k) Push(net, wave + std::to_string(k) + "b_eb", order);
  Push(net, socket + "_eb", order);
  Push(net, socket + "_wb", order);
  for (int k = 1; k <= waves; ++k) Push(net, wave + std::to_string(k) + "a_wb", order);
}

void MergeOrder(const RoadNetwork& net, const std::string& straight, const std::string& socket,
                const std::string& wave, int waves, std::vector<int>* order) {
  // Merge._try_plug_into_previous_block: keys start (taper, waves' first arcs), the taper's
  // adverse start (taper back, westbound waves' arcs from the socket side), the socket
  // road, its adverse, then per wave its eastbound middle and its westbound middle.
  Push(net, straight + "_eb", order);
  for (int k = 1; k <= waves; ++k) Push(net, wave + std::to_string(k) + "a_eb", order);
  Push(net, straight + "_wb", order);
  for (int k = 1; k <= waves; ++k) Push(net, wave + std::to_string(k) + "b_wb", order);
  Push(net, socket + "_eb", order);
  Push(net, socket + "_wb", order);
  for (int k = 1; k <= waves; ++k) {
    Push(net, wave + std::to_string(k) + "b_eb", order);
    Push(net, wave + std::to_string(k) + "a_wb", order);
  }
}

std::vector<LaneSpec> StraightLanes(double x0, double x1, const std::vector<LaneLines>& lines) {
  std::vector<LaneSpec> lanes;
  for (size_t k = 0; k < lines.size(); ++k) {
    const double y = -static_cast<double>(k) * kLaneWidth;
    LaneSpec spec;
    spec.shape = LaneShape::Straight({x0, y}, {x1, y});
    SetLines(&spec, lines[k]);
    lanes.push_back(spec);
  }
  return lanes;
}

std::pair<LaneSpec, LaneSpec> WaveLane(double x0, double x1, double y0, double shift,
                                       LaneLines lines) {
  // Each arc covers half the length and half the shift: r sin a = L / 2, r (1 - cos a) =
  // |shift| / 2, so tan(a / 2) = |shift| / L.
  const double half = (x1 - x0) / 2;
  const double angle = 2 * std::atan(std::fabs(shift) / (x1 - x0));
  const double radius = half / std::sin(angle);
  const double turn = shift > 0 ? -angle : angle;  // to the right: clockwise
  LaneSpec first, second;
  first.shape = LaneShape::ArcFrom({x0, y0}, 0, radius, turn);
  second.shape = LaneShape::ArcFrom(first.shape.end(), turn, radius, -turn);
  SetLines(&first, lines);
  SetLines(&second, lines);
  return {first, second};
}

std::vector<SpawnRoad> CorridorSpawns(std::pair<int, int> entry, std::pair<int, int> exit,
                                      int slots_per_lane) {
  SpawnRoad east, west;
  east.road = entry.first;
  east.destinations = {exit.first};
  west.road = exit.second;
  west.destinations = {entry.second};
  east.slots_per_lane = west.slots_per_lane = slots_per_lane;
  return {east, west};
}

}  // namespace copo::sim
