#include "render/render.h"

#include <cairo.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

namespace copo::render {
namespace {

using sim::LaneShape;
using sim::LineType;
using sim::Vec2;

struct Rgb {
  double r = 0, g = 0, b = 0;
};

Rgb Mix(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

Rgb Hsv(double h, double s, double v) {
  const double h6 = std::fmod(h, 1.0) * 6;
  const int i = static_cast<int>(h6);
  const double f = h6 - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i % 6) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

// Golden-ratio hue steps keep consecutive ids far apart on the colour wheel.
Rgb AgentColour(sim::AgentId id) {
  return Hsv(std::fmod(0.11 + static_cast<double>(id) * 0.6180339887498949, 1.0), 0.85, 0.98);
}

constexpr Rgb kBackground{0.97, 0.97, 0.96};
constexpr Rgb kRoad{0.45, 0.46, 0.48};
constexpr Rgb kCurb{0.80, 0.79, 0.76};
constexpr Rgb kWhite{1, 1, 1};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kYellow{0.98, 0.80, 0.20};
constexpr Rgb kBooth{0.80, 0.42, 0.12};
constexpr Rgb kCrash{0.86, 0.04, 0.10};
constexpr Rgb kOutOfRoad{1.00, 0.55, 0.00};
constexpr Rgb kSuccess{0.10, 0.72, 0.28};
constexpr Rgb kDead{0.84, 0.84, 0.84};
constexpr Rgb kText{0.12, 0.12, 0.14};

void SetColour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

// Height of the caption band above the map; even, so that video frames stay even.
constexpr int kCaptionPx = 48;
constexpr int kSuccessMarkSteps = 10;  // frames keep a success dot this long

// Maps world metres to image pixels: the shown rectangle scaled to fit, y flipped, below
// the caption band.
struct View {
  Vec2 lo, hi;                // world rectangle shown, metres
  double scale = 1;           // pixels per metre
  int width = 0, height = 0;  // whole image, caption included

  double Metres(double pixels) const { return pixels / scale; }
  Vec2 ToPixels(Vec2 p) const { return {(p.x - lo.x) * scale, kCaptionPx + (hi.y - p.y) * scale}; }
  void Apply(cairo_t* cr) const {
    cairo_identity_matrix(cr);
    cairo_translate(cr, 0, kCaptionPx);
    cairo_scale(cr, scale, -scale);
    cairo_translate(cr, -lo.x, -hi.y);
  }
};

// Segments that draw a lane's centre line or an offset of it: one for a straight lane, one
// per half metre or so for an arc (smooth at the scales drawn).
int Segments(const LaneShape& shape) {
  if (!shape.is_arc()) return 1;
  return std::max(2, static_cast<int>(std::ceil(shape.length() / 0.5)));
}

// The line at offset d of `lane`, left out where it runs inside another lane of the same
// road: a taper's lanes fan out of one lane and overlap, and the lines between them only
// mean something once the lanes have come apart.
void LinePath(cairo_t* cr, const sim::RoadNetwork& net, const sim::Lane& lane, double d) {
  constexpr double kInside = 0.25;  // metres inside the other lane's edge
  const std::vector<int>& siblings = net.road(lane.road).lanes;
  const double len = lane.shape.length();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.5)));
  bool drawing = false;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = lane.shape.Position(len * i / n, d);
    bool hidden = false;
    for (int other : siblings) {
      if (other == lane.id) continue;
      const sim::Lane& o = net.lane(other);
      double s, od;
      o.shape.LocalCoordinates(p, &s, &od);
      hidden |= s > 0 && s < o.shape.length() && std::fabs(od) < o.width / 2 - kInside;
    }
    if (hidden) {
      drawing = false;
      continue;
    }
    if (drawing)
      cairo_line_to(cr, p.x, p.y);
    else
      cairo_move_to(cr, p.x, p.y);
    drawing = true;
  }
}

// The band d0 <= d <= d1 of a lane as a closed path. With d0 < d1 every band winds the same
// way, so bands filled together under the winding rule never cancel where they overlap.
void BandPath(cairo_t* cr, const LaneShape& shape, double d0, double d1) {
  const int n = Segments(shape);
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = shape.Position(shape.length() * i / n, d1);
    if (i == 0)
      cairo_move_to(cr, p.x, p.y);
    else
      cairo_line_to(cr, p.x, p.y);
  }
  for (int i = n; i >= 0; --i) {
    const Vec2 p = shape.Position(shape.length() * i / n, d0);
    cairo_line_to(cr, p.x, p.y);
  }
  cairo_close_path(cr);
}

void BoxPath(cairo_t* cr, Vec2 center, double heading, double length, double width) {
  cairo_save(cr);
  cairo_translate(cr, center.x, center.y);
  cairo_rotate(cr, heading);
  cairo_rectangle(cr, -length / 2, -width / 2, length, width);
  cairo_restore(cr);
}

// The roads' extent, curbs and booths included (RoadNetwork::Bounds pads by its look-up
// grid's cell, which would leave an uneven border).
void MapBounds(const sim::ScenarioMap& map, Vec2* lo, Vec2* hi) {
  *lo = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  *hi = {-lo->x, -lo->y};
  auto add = [&](Vec2 p) {
    *lo = {std::min(lo->x, p.x), std::min(lo->y, p.y)};
    *hi = {std::max(hi->x, p.x), std::max(hi->y, p.y)};
  };
  for (const sim::Lane& l : map.net.lanes()) {
    const double e = l.width / 2 + sim::kCurbOffset + sim::kCurbWidth;
    const int n = std::max(2, static_cast<int>(l.shape.length()));
    for (int i = 0; i <= n; ++i)
      for (double d : {-e, e}) add(l.shape.Position(l.shape.length() * i / n, d));
  }
  for (const sim::StaticBox& b : map.booths) {
    for (double u : {-0.5, 0.5})
      for (double v : {-0.5, 0.5})
        add(b.center + Vec2{u * b.length, v * b.width}.Rotated(b.heading));
  }
  if (lo->x > hi->x) *lo = *hi = {0, 0};  // an empty map
}

// Fits the map into long_side_px on its longer side, the image sizes rounded up to even
// numbers (H.264 with yuv420p needs them) and the shown rectangle widened to match.
View FitView(const sim::ScenarioMap& map, const RenderOptions& opt) {
  Vec2 lo, hi;
  MapBounds(map, &lo, &hi);
  const Vec2 m{opt.margin_m, opt.margin_m};
  lo = lo - m;
  hi = hi + m;
  View v;
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, 1.0});
  v.scale = std::max(opt.long_side_px, 16) / extent;
  auto even = [](double px) { return 2 * static_cast<int>(std::ceil(px / 2)); };
  v.width = even((hi.x - lo.x) * v.scale);
  const int map_h = even((hi.y - lo.y) * v.scale);
  v.height = kCaptionPx + map_h;
  const Vec2 grow{(v.width / v.scale - (hi.x - lo.x)) / 2, (map_h / v.scale - (hi.y - lo.y)) / 2};
  v.lo = lo - grow;
  v.hi = hi + grow;
  return v;
}

// One lane line; lines shared by two lanes (both sides of a centre line, a separator) are
// kept once so broken dashes from opposite directions do not interleave.
struct LineDraw {
  const sim::Lane* lane = nullptr;
  double d = 0;
  LineType type = LineType::kNone;
};

int LinePriority(LineType t) {
  switch (t) {
    case LineType::kContinuousYellow:
      return 4;
    case LineType::kContinuousWhite:
      return 3;
    case LineType::kBrokenYellow:
      return 2;
    case LineType::kBrokenWhite:
      return 1;
    case LineType::kNone:
      return 0;
  }
  return 0;
}

std::vector<LineDraw> CollectLines(const sim::RoadNetwork& net) {
  using Key = std::array<long, 6>;
  auto grid = [](double v) { return std::lround(v * 10); };  // 0.1 m
  std::map<Key, LineDraw> lines;
  for (const sim::Lane& l : net.lanes()) {
    for (const auto& [type, d] :
         {std::pair{l.left, l.width / 2}, std::pair{l.right, -l.width / 2}}) {
      if (type == LineType::kNone) continue;
      Vec2 a = l.shape.Position(0, d), b = l.shape.Position(l.shape.length(), d);
      const Vec2 mid = l.shape.Position(l.shape.length() / 2, d);
      if (std::tie(a.x, a.y) > std::tie(b.x, b.y)) std::swap(a, b);
      const Key key{grid(a.x), grid(a.y), grid(b.x), grid(b.y), grid(mid.x), grid(mid.y)};
      auto it = lines.find(key);
      if (it == lines.end() || LinePriority(type) > LinePriority(it->second.type))
        lines[key] = {&l, d, type};
    }
  }
  std::vector<LineDraw> out;
  for (const auto& [key, line] : lines) out.push_back(line);
  return out;
}

// The static picture: background, curbs, road surfaces, lane lines, parking spaces, booths.
SurfacePtr DrawBackground(const sim::ScenarioMap& map, const View& view) {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, view.width, view.height));
  ContextPtr ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  SetColour(cr, kBackground);
  cairo_paint(cr);
  view.Apply(cr);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  const sim::RoadNetwork& net = map.net;

  // curbs first: the road surface covers them where roads meet
  const double c0 = sim::kCurbOffset, c1 = sim::kCurbOffset + sim::kCurbWidth;
  for (const sim::Lane& l : net.lanes()) {
    if (l.curb_left) BandPath(cr, l.shape, l.width / 2 + c0, l.width / 2 + c1);
    if (l.curb_right) BandPath(cr, l.shape, -l.width / 2 - c1, -l.width / 2 - c0);
  }
  SetColour(cr, kCurb);
  cairo_fill(cr);

  // all surfaces in one fill, so no antialiasing seams show between adjacent lanes
  for (const sim::Lane& l : net.lanes()) BandPath(cr, l.shape, -l.width / 2, l.width / 2);
  SetColour(cr, kRoad);
  cairo_fill(cr);

  const double line_w = std::max(0.15, view.Metres(1.4));
  cairo_set_line_width(cr, line_w);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const LineDraw& line : CollectLines(net)) {
    const bool yellow =
        line.type == LineType::kBrokenYellow || line.type == LineType::kContinuousYellow;
    const double dash[2] = {3.0, 3.0};  // metres
    cairo_set_dash(cr, dash, sim::IsContinuous(line.type) ? 0 : 2, 0);
    LinePath(cr, net, *line.lane, line.d);
    SetColour(cr, yellow ? kYellow : kWhite, 0.95);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  // parking spaces: the outline of the lane into each space
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  for (const sim::ParkingSpace& space : map.spaces) {
    if (space.road < 0 || space.road >= net.num_roads()) continue;
    for (int lane : net.road(space.road).lanes) {
      const sim::Lane& l = net.lane(lane);
      BandPath(cr, l.shape, -l.width / 2, l.width / 2);
    }
  }
  SetColour(cr, kWhite);
  cairo_set_line_width(cr, line_w * 1.3);
  cairo_stroke(cr);

  for (const sim::StaticBox& b : map.booths) BoxPath(cr, b.center, b.heading, b.length, b.width);
  SetColour(cr, kBooth);
  cairo_fill_preserve(cr);
  SetColour(cr, Mix(kBooth, kBlack, 0.45));
  cairo_set_line_width(cr, view.Metres(1.0));
  cairo_stroke(cr);
  return surface;
}

// A picture under construction: a copy of the background with a context to draw on.
struct Canvas {
  SurfacePtr surface;
  ContextPtr ctx;
  cairo_t* cr() const { return ctx.get(); }
};

Canvas StartCanvas(cairo_surface_t* background, const View& view) {
  Canvas c;
  c.surface.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, view.width, view.height));
  c.ctx.reset(cairo_create(c.surface.get()));
  cairo_set_source_surface(c.cr(), background, 0, 0);
  cairo_paint(c.cr());
  return c;
}

// Markers, in pixel coordinates so that they keep their size at every scale.
void Ring(cairo_t* cr, Vec2 p, Rgb c) {
  cairo_new_path(cr);
  cairo_arc(cr, p.x, p.y, 2.6, 0, 2 * M_PI);
  SetColour(cr, kWhite);
  cairo_fill_preserve(cr);
  SetColour(cr, c);
  cairo_set_line_width(cr, 1.4);
  cairo_stroke(cr);
}

void Dot(cairo_t* cr, Vec2 p, Rgb c, double alpha = 1.0) {
  cairo_new_path(cr);
  cairo_arc(cr, p.x, p.y, 4.4, 0, 2 * M_PI);
  SetColour(cr, c, alpha);
  cairo_fill_preserve(cr);
  SetColour(cr, kWhite, alpha);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
}

void Cross(cairo_t* cr, Vec2 p, Rgb c) {
  constexpr double r = 4.0;
  cairo_new_path(cr);
  cairo_move_to(cr, p.x - r, p.y - r);
  cairo_line_to(cr, p.x + r, p.y + r);
  cairo_move_to(cr, p.x - r, p.y + r);
  cairo_line_to(cr, p.x + r, p.y - r);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // a white halo keeps the cross readable on the grey road and on coloured paths
  SetColour(cr, kWhite);
  cairo_set_line_width(cr, 4.2);
  cairo_stroke_preserve(cr);
  SetColour(cr, c);
  cairo_set_line_width(cr, 2.2);
  cairo_stroke(cr);
}

// The end marker of an event, none for an agent still driving.
void EndMarker(cairo_t* cr, Vec2 p, sim::Event e) {
  switch (e) {
    case sim::Event::kSuccess:
      Dot(cr, p, kSuccess);
      break;
    case sim::Event::kCrashVehicle:
    case sim::Event::kCrashObject:
      Cross(cr, p, kCrash);
      break;
    case sim::Event::kOutOfRoad:
      Cross(cr, p, kOutOfRoad);
      break;
    case sim::Event::kHorizon:
    case sim::Event::kNone:
      break;
  }
}

void Text(cairo_t* cr, double x, double y, double size, bool bold, const std::string& s) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  SetColour(cr, kText);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

double TextWidth(cairo_t* cr, double size, const std::string& s) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  return ext.x_advance;
}

std::string Format(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string Counts(const sim::EpisodeSummary& s) {
  std::string out = Format("success %d · crash %d · out of road %d", s.success,
                           s.crash_vehicle + s.crash_object, s.out_of_road);
  if (s.crash_object > 0) out += Format(" (booth %d)", s.crash_object);
  if (s.horizon > 0) out += Format(" · horizon %d", s.horizon);
  if (s.unfinished > 0) out += Format(" · driving %d", s.unfinished);
  return out;
}

// Caption band: a bold title line and a line of counts, with the marker legend on the
// right of the second line when `legend` is set.
void Caption(cairo_t* cr, const View& view, const std::string& title, const std::string& counts,
             bool legend) {
  cairo_identity_matrix(cr);
  SetColour(cr, kBackground);
  cairo_rectangle(cr, 0, 0, view.width, kCaptionPx);
  cairo_fill(cr);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.12);
  cairo_rectangle(cr, 0, kCaptionPx - 1, view.width, 1);
  cairo_fill(cr);
  Text(cr, 10, 19, 15, true, title);
  Text(cr, 10, 38, 12, false, counts);
  if (!legend) return;
  constexpr double kSize = 12;
  struct Item {
    const char* label;
    int kind;
  };
  const Item items[] = {{"spawn", 0}, {"success", 1}, {"crash", 2}, {"out of road", 3}};
  double x = view.width - 10;
  for (int i = 3; i >= 0; --i) {
    x -= TextWidth(cr, kSize, items[i].label);
    Text(cr, x, 38, kSize, false, items[i].label);
    const Vec2 p{x - 9, 34};
    if (items[i].kind == 0) Ring(cr, p, kText);
    if (items[i].kind == 1) Dot(cr, p, kSuccess);
    if (items[i].kind == 2) Cross(cr, p, kCrash);
    if (items[i].kind == 3) Cross(cr, p, kOutOfRoad);
    x -= 30;
  }
}

std::string Title(const sim::EpisodeLog& log, const sim::ScenarioMap& map, const RenderOptions& opt,
                  const std::string& middle) {
  std::string t = (log.scenario.empty() ? map.name : log.scenario) +
                  Format(" · seed %llu", static_cast<unsigned long long>(opt.seed));
  if (!middle.empty()) t += " · " + middle;
  if (!opt.note.empty()) t += " · " + opt.note;
  return t;
}

Status WritePng(cairo_surface_t* surface, const std::string& path) {
  cairo_surface_flush(surface);
  const cairo_status_t st = cairo_surface_write_to_png(surface, path.c_str());
  if (st != CAIRO_STATUS_SUCCESS)
    return Status::IoError("cannot write " + path + ": " + cairo_status_to_string(st));
  return Status::Ok();
}

Status CheckLog(const sim::EpisodeLog& log) {
  if (log.rows.empty()) return Status::Invalid("the episode log is empty (was Begin called?)");
  return Status::Ok();
}

// The last row of `t` at or before `step`, or nullptr.
const sim::LogRow* RowAt(const sim::EpisodeLog& log, const sim::AgentTrack& t, int step) {
  auto it = std::upper_bound(t.rows.begin(), t.rows.end(), step,
                             [&](int s, int row) { return s < log.rows[row].step; });
  return it == t.rows.begin() ? nullptr : &log.rows[*(it - 1)];
}

// Draws the vehicles present at the end of `step`, their tails, and recent success dots.
class FrameDrawer {
 public:
  FrameDrawer(const sim::EpisodeLog& log, const sim::VehicleParams& params, const View& view,
              const RenderOptions& opt)
      : log_(log), params_(params), view_(view), opt_(opt), tracks_(sim::BuildTracks(log)) {}

  void Draw(cairo_t* cr, int step) const {
    view_.Apply(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    // tails below every box
    for (const sim::AgentTrack& t : tracks_) {
      if (step < t.first_step || step > t.last_step || opt_.trail_steps <= 0) continue;
      cairo_new_path(cr);
      for (int r : t.rows) {
        const sim::LogRow& row = log_.rows[r];
        if (row.step < step - opt_.trail_steps || row.step > step) continue;
        cairo_line_to(cr, row.x, row.y);
      }
      SetColour(cr, AgentColour(t.id), 0.6);
      cairo_set_line_width(cr, view_.Metres(2.0));
      cairo_stroke(cr);
    }
    // dead vehicles first, so live ones pass over them
    for (int pass = 0; pass < 2; ++pass) {
      for (const sim::AgentTrack& t : tracks_) {
        bool dead = false;
        const sim::LogRow* row = Present(t, step, &dead);
        if (row == nullptr || dead != (pass == 0)) continue;
        Car(cr, *row, dead ? kDead : AgentColour(t.id));
      }
    }
    cairo_identity_matrix(cr);
    for (const sim::AgentTrack& t : tracks_) {
      if (t.end != sim::Event::kSuccess || step < t.last_step ||
          step >= t.last_step + kSuccessMarkSteps)
        continue;
      const sim::LogRow& row = log_.rows[t.rows.back()];
      const double fade = 1.0 - static_cast<double>(step - t.last_step) / kSuccessMarkSteps;
      Dot(cr, view_.ToPixels({row.x, row.y}), kSuccess, fade);
    }
  }

  // Vehicles on the road and counts of ended agents at the end of `step`.
  std::string Counts(int step) const {
    sim::EpisodeSummary s;
    int present = 0;
    for (const sim::AgentTrack& t : tracks_) {
      bool dead = false;
      if (Present(t, step, &dead) != nullptr) ++present;
      if (t.first_step > step) continue;
      ++s.agents;
      const sim::Event e = step >= t.last_step ? t.end : sim::Event::kNone;
      if (e == sim::Event::kSuccess) ++s.success;
      if (e == sim::Event::kCrashVehicle) ++s.crash_vehicle;
      if (e == sim::Event::kCrashObject) ++s.crash_object;
      if (e == sim::Event::kOutOfRoad) ++s.out_of_road;
      if (e == sim::Event::kHorizon) ++s.horizon;
    }
    return Format("%d vehicles · ", present) + render::Counts(s);
  }

  // The row to draw for `t` at `step`: live while it drives (and at the step it ended),
  // dead for dead_steps after any ending but success; nullptr when it is not on the road.
  static bool Wrecked(sim::Event e) { return e != sim::Event::kNone && e != sim::Event::kSuccess; }
  const sim::LogRow* Present(const sim::AgentTrack& t, int step, bool* dead) const {
    if (step < t.first_step) return nullptr;
    if (step <= t.last_step) {
      *dead = step == t.last_step && Wrecked(t.end);
      return RowAt(log_, t, step);
    }
    if (Wrecked(t.end) && step < t.last_step + log_.dead_steps) {
      *dead = true;
      return &log_.rows[t.rows.back()];
    }
    return nullptr;
  }

  const std::vector<sim::AgentTrack>& tracks() const { return tracks_; }

  // A car body with a darker windscreen, which shows the heading.
  void Car(cairo_t* cr, const sim::LogRow& row, Rgb colour, bool outline = true) const {
    const double L = params_.length, W = params_.width;
    BoxPath(cr, {row.x, row.y}, row.heading, L, W);
    SetColour(cr, colour);
    cairo_fill_preserve(cr);
    SetColour(cr, Mix(colour, kBlack, outline ? 0.6 : 0.3));
    cairo_set_line_width(cr, view_.Metres(outline ? 1.0 : 0.6));
    cairo_stroke(cr);
    if (!outline) return;
    const Vec2 fwd = sim::Heading(row.heading);
    BoxPath(cr, Vec2{row.x, row.y} + fwd * (L * 0.18), row.heading, L * 0.16, W * 0.8);
    SetColour(cr, Mix(colour, kBlack, 0.55), 0.8);
    cairo_fill(cr);
  }

 private:
  const sim::EpisodeLog& log_;
  const sim::VehicleParams& params_;
  const View& view_;
  const RenderOptions& opt_;
  std::vector<sim::AgentTrack> tracks_;
};

// Finds an executable: a name with a slash is taken as is, otherwise looked up on PATH.
bool FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string dirs = path;
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    if (access((dir + "/" + name).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

// Single-quotes a word for /bin/sh.
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

Status RenderTrajectories(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                          const sim::EpisodeLog& log, const RenderOptions& opt,
                          const std::string& png_path) {
  if (Status st = CheckLog(log); !st.ok()) return st;
  const View view = FitView(map, opt);
  SurfacePtr background = DrawBackground(map, view);
  Canvas canvas = StartCanvas(background.get(), view);
  cairo_t* cr = canvas.cr();
  const std::vector<sim::AgentTrack> tracks = sim::BuildTracks(log);

  view.Apply(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, view.Metres(2.0));
  for (const sim::AgentTrack& t : tracks) {
    cairo_new_path(cr);
    for (int r : t.rows) cairo_line_to(cr, log.rows[r].x, log.rows[r].y);
    SetColour(cr, AgentColour(t.id), 0.9);
    cairo_stroke(cr);
  }
  // markers above every path: spawns, then ends
  cairo_identity_matrix(cr);
  for (const sim::AgentTrack& t : tracks) {
    const sim::LogRow& first = log.rows[t.rows.front()];
    Ring(cr, view.ToPixels({first.x, first.y}), AgentColour(t.id));
  }
  for (const sim::AgentTrack& t : tracks) {
    const sim::LogRow& last = log.rows[t.rows.back()];
    EndMarker(cr, view.ToPixels({last.x, last.y}), t.end);
  }

  const sim::EpisodeSummary sum = sim::Summarize(log);
  const std::string middle = Format("%d agents · %d steps · success rate %.1f %%", sum.agents,
                                    log.num_steps, 100.0 * sum.SuccessRate());
  Caption(cr, view, Title(log, map, opt, middle), Counts(sum), /*legend=*/true);
  return WritePng(canvas.surface.get(), png_path);
}

// The log is usable and `step` lies inside it.
static Status CheckStep(const sim::EpisodeLog& log, int step) {
  if (Status st = CheckLog(log); !st.ok()) return st;
  if (step < 0 || step > log.num_steps)
    return Status::Invalid(Format("step %d outside the episode's 0..%d", step, log.num_steps));
  return Status::Ok();
}

Status RenderFrame(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                   const sim::EpisodeLog& log, int step, const RenderOptions& opt,
                   const std::string& png_path) {
  if (Status st = CheckStep(log, step); !st.ok()) return st;
  const View view = FitView(map, opt);
  SurfacePtr background = DrawBackground(map, view);
  Canvas canvas = StartCanvas(background.get(), view);
  const FrameDrawer drawer(log, params, view, opt);
  drawer.Draw(canvas.cr(), step);
  Caption(canvas.cr(), view,
          Title(log, map, opt, Format("step %d · %.1f s", step, step * sim::kStepSeconds)),
          drawer.Counts(step), /*legend=*/false);
  return WritePng(canvas.surface.get(), png_path);
}

Status RenderVideo(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                   const sim::EpisodeLog& log, const RenderOptions& opt,
                   const std::string& mp4_path) {
  if (Status st = CheckLog(log); !st.ok()) return st;
  if (opt.fps <= 0 || opt.video_stride <= 0)
    return Status::Invalid("RenderVideo needs fps > 0 and video_stride > 0");
  if (!FindProgram(opt.ffmpeg))
    return Status::NotFound("RenderVideo needs ffmpeg, but '" + opt.ffmpeg +
                            "' is not an executable on PATH; install ffmpeg or set "
                            "RenderOptions::ffmpeg");
  const View view = FitView(map, opt);
  SurfacePtr background = DrawBackground(map, view);
  const FrameDrawer drawer(log, params, view, opt);

  // Cairo's ARGB32 is a native-endian 32-bit word: bytes B, G, R, A on little-endian.
  const char* pix_fmt = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? "bgra" : "argb";
  const std::string cmd =
      ShellQuote(opt.ffmpeg) + " -hide_banner -loglevel error -y -f rawvideo -pix_fmt " + pix_fmt +
      Format(" -s %dx%d -r %d", view.width, view.height, opt.fps) +
      " -i - -pix_fmt yuv420p -vcodec libx264 -preset veryfast -crf 23 " + ShellQuote(mp4_path);

  // A dying ffmpeg must surface as a write error, not kill this process with SIGPIPE.
  struct sigaction ignore = {}, saved = {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &saved);
  FILE* pipe = popen(cmd.c_str(), "w");
  if (pipe == nullptr) {
    sigaction(SIGPIPE, &saved, nullptr);
    return Status::IoError("cannot start ffmpeg: " + cmd);
  }
  // Frames are megabytes: small stdio and pipe buffers would make the writes and the
  // context switches cost more than drawing the frames.
  std::setvbuf(pipe, nullptr, _IOFBF, 1 << 20);
#ifdef F_SETPIPE_SZ
  fcntl(fileno(pipe), F_SETPIPE_SZ, 1 << 20);
#endif
  Canvas canvas = StartCanvas(background.get(), view);
  cairo_t* cr = canvas.cr();
  const int stride = cairo_image_surface_get_stride(canvas.surface.get());
  const size_t row_bytes = static_cast<size_t>(view.width) * 4;
  bool write_failed = false;
  auto frame = [&](int step) {
    cairo_identity_matrix(cr);
    cairo_set_source_surface(cr, background.get(), 0, 0);
    cairo_paint(cr);
    drawer.Draw(cr, step);
    Caption(cr, view,
            Title(log, map, opt, Format("step %d · %.1f s", step, step * sim::kStepSeconds)),
            drawer.Counts(step), /*legend=*/false);
    cairo_surface_flush(canvas.surface.get());
    const unsigned char* data = cairo_image_surface_get_data(canvas.surface.get());
    if (static_cast<size_t>(stride) == row_bytes) {
      const size_t bytes = row_bytes * view.height;
      write_failed = std::fwrite(data, 1, bytes, pipe) != bytes;
      return;
    }
    for (int y = 0; y < view.height && !write_failed; ++y)
      write_failed =
          std::fwrite(data + static_cast<size_t>(y) * stride, 1, row_bytes, pipe) != row_bytes;
  };
  int last = -1;
  for (int step = 0; step <= log.num_steps && !write_failed; step += opt.video_stride) {
    frame(step);
    last = step;
  }
  if (last != log.num_steps && !write_failed) frame(log.num_steps);  // always show the end
  const int rc = pclose(pipe);
  sigaction(SIGPIPE, &saved, nullptr);
  if (write_failed || rc != 0)
    return Status::IoError(Format("ffmpeg failed writing %s (exit status %d)", mp4_path.c_str(),
                                  WIFEXITED(rc) ? WEXITSTATUS(rc) : rc));
  return Status::Ok();
}

Status RenderSnapshot(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                      const sim::EpisodeLog& log, int step, const RenderOptions& opt,
                      const std::string& png_path) {
  if (Status st = CheckStep(log, step); !st.ok()) return st;
  const View view = FitView(map, opt);
  SurfacePtr background = DrawBackground(map, view);
  Canvas canvas = StartCanvas(background.get(), view);
  cairo_t* cr = canvas.cr();
  const FrameDrawer drawer(log, params, view, opt);
  const int w = std::max(opt.snapshot_window, 0);

  view.Apply(cr);
  // vehicles left as obstacles at `step`, under the moving ones
  for (const sim::AgentTrack& t : drawer.tracks()) {
    bool dead = false;
    const sim::LogRow* row = drawer.Present(t, step, &dead);
    if (row != nullptr && dead) drawer.Car(cr, *row, kDead);
  }
  // time runs light to dark, every snapshot_stride-th step; later boxes cover earlier ones
  const int stride = std::max(opt.snapshot_stride, 1);
  for (int k = step - w; k <= step + w; k += stride) {
    if (k < 0 || k > log.num_steps || k == step) continue;
    const double f = static_cast<double>(k - (step - w)) / (2 * w);
    for (const sim::AgentTrack& t : drawer.tracks()) {
      if (k < t.first_step || k > t.last_step) continue;
      const Rgb c = AgentColour(t.id);
      const Rgb shade =
          f < 0.5 ? Mix(Mix(c, kWhite, 0.8), c, f * 2) : Mix(c, Mix(c, kBlack, 0.5), (f - 0.5) * 2);
      drawer.Car(cr, *RowAt(log, t, k), shade, /*outline=*/false);
    }
  }
  // the chosen step on top, in the agents' own colours
  for (const sim::AgentTrack& t : drawer.tracks()) {
    if (step < t.first_step || step > t.last_step) continue;
    drawer.Car(cr, *RowAt(log, t, step), AgentColour(t.id));
  }
  Caption(cr, view,
          Title(log, map, opt,
                Format("step %d · %.1f s · ±%d steps every %d, light to dark", step,
                       step * sim::kStepSeconds, w, stride)),
          drawer.Counts(step), /*legend=*/false);
  return WritePng(canvas.surface.get(), png_path);
}

}  // namespace copo::render
