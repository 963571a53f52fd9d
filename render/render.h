// Top-down pictures and videos of a recorded episode, drawn with Cairo: the scenario's roads
// (surfaces, lane lines, curbs, toll booths, parking spaces) under the vehicles of an
// sim::EpisodeLog. Rendering depends on sim/ and never the reverse (STYLE: sim/ stays headless).
//
// Every picture fits the map into RenderOptions::long_side_px pixels on its longer side,
// x to the right and y up, below a caption band naming the scenario, seed and outcome.
#pragma once

#include <cstdint>
#include <string>

#include "common/status.h"
#include "sim/episode_log.h"
#include "sim/scenario.h"
#include "sim/vehicle.h"

namespace copo::render {

struct RenderOptions {
  uint64_t seed = 0;              // shown in the caption
  std::string note;               // extra caption text (e.g. the policy's name); may be empty
  int long_side_px = 1000;        // map extent along its longer side, pixels
  double margin_m = 4.0;          // empty border around the roads, metres
  int trail_steps = 15;           // RenderFrame / RenderVideo: past positions drawn as a tail
  int video_stride = 1;           // RenderVideo: draw every k-th step
  int fps = 10;                   // RenderVideo: 10 is real time at 0.1 s per step
  int snapshot_window = 25;       // RenderSnapshot: steps shown before and after the chosen one
  int snapshot_stride = 5;        // RenderSnapshot: draw every k-th of them (every step smears)
  std::string ffmpeg = "ffmpeg";  // program name (searched on PATH) or path
};

// The whole episode as one picture: every agent's path as a polyline in its own colour,
// a ring where it spawned, a green dot where it succeeded, a cross where it crashed (red)
// or left the road (orange). Writes a PNG.
Status RenderTrajectories(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                          const sim::EpisodeLog& log, const RenderOptions& opt,
                          const std::string& png_path);

// The vehicles present at the end of env step `step` as oriented boxes in their agents'
// colours (crashed ones grey, for as long as they stay on the road), with short tails.
// REQUIRES: 0 <= step <= log.num_steps (else Status::Invalid).
Status RenderFrame(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                   const sim::EpisodeLog& log, int step, const RenderOptions& opt,
                   const std::string& png_path);

// Every video_stride-th step as a frame, encoded to H.264 by piping raw frames into ffmpeg.
// Fails with a clear message when ffmpeg is missing or exits with an error.
Status RenderVideo(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                   const sim::EpisodeLog& log, const RenderOptions& opt,
                   const std::string& mp4_path);

// The paper's snapshot view: every vehicle's positions over the snapshot_window steps
// before and after `step`, light (past) to dark (future), with the vehicles at `step` drawn
// on top in their own colours.
// REQUIRES: 0 <= step <= log.num_steps (else Status::Invalid).
Status RenderSnapshot(const sim::ScenarioMap& map, const sim::VehicleParams& params,
                      const sim::EpisodeLog& log, int step, const RenderOptions& opt,
                      const std::string& png_path);

}  // namespace copo::render
