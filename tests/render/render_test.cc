// The pictures a user looks at: a trajectories PNG with roads and coloured paths, and a
// playable MP4.
#include "render/render.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "rollout_worker/episode_runner.h"
#include "rollout_worker/policy.h"
#include "sim/episode_log.h"

namespace copo::render {
namespace {

namespace fs = std::filesystem;

struct Recorded {
  std::unique_ptr<sim::MultiAgentEnv> env;
  sim::EpisodeLog log;
};

Recorded RecordEpisode(const std::string& scenario, int max_steps) {
  proto::EnvConfig c;
  c.set_scenario(scenario);
  c.set_num_agents(8);
  c.set_max_episode_steps(max_steps);
  auto env = sim::MultiAgentEnv::Create(c);
  EXPECT_TRUE(env.ok());
  Recorded r;
  r.env = std::move(env.value());
  worker::HeuristicPolicy policy(*r.env);
  sim::EpisodeRecorder recorder;
  worker::EpisodeHooks hooks;
  hooks.after_reset = [&](const sim::MultiAgentEnv& e) { recorder.Begin(e); };
  hooks.after_step = [&](const sim::MultiAgentEnv& e) { recorder.Record(e); };
  worker::RunEpisode(*r.env, policy, 7, hooks);
  r.log = recorder.Take();
  return r;
}

struct PixelCounts {
  int width = 0, height = 0;
  double road = 0, background = 0, coloured = 0;  // fractions of all pixels
};

PixelCounts CountPixels(const std::string& png) {
  PixelCounts c;
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return c;
  }
  cairo_surface_flush(s);
  c.width = cairo_image_surface_get_width(s);
  c.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  long road = 0, background = 0, coloured = 0;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const uint32_t px = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
      const int r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
      const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
      if (hi - lo < 12 && hi > 100 && hi < 135) ++road;  // asphalt grey
      if (hi > 240 && hi - lo < 8) ++background;         // paper white
      if (hi - lo > 90) ++coloured;                      // trajectories, markers
    }
  cairo_surface_destroy(s);
  const double n = double(c.width) * c.height;
  c.road = road / n;
  c.background = background / n;
  c.coloured = coloured / n;
  return c;
}

TEST(Render, TrajectoriesPictureShowsRoadsAndPaths) {
  const fs::path dir = fs::temp_directory_path() / "copo_render_test";
  fs::create_directories(dir);
  for (const char* scenario : {"roundabout", "tollgate", "parkinglot"}) {
    Recorded r = RecordEpisode(scenario, 300);
    ASSERT_GT(r.log.rows.size(), 100u);
    const std::string png = (dir / (std::string(scenario) + ".png")).string();
    RenderOptions opt;
    ASSERT_TRUE(RenderTrajectories(r.env->map(), r.env->vehicle_params(), r.log, opt, png).ok());
    const PixelCounts c = CountPixels(png);
    EXPECT_GE(std::max(c.width, c.height), 1000) << scenario;
    EXPECT_GT(c.road, 0.04) << scenario;
    EXPECT_GT(c.background, 0.10) << scenario;
    EXPECT_GT(c.coloured, 0.002) << scenario;
  }
}

TEST(Render, VideoIsAPlayableMp4) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const fs::path dir = fs::temp_directory_path() / "copo_render_test";
  fs::create_directories(dir);
  Recorded r = RecordEpisode("intersection", 60);
  const std::string mp4 = (dir / "intersection.mp4").string();
  fs::remove(mp4);
  RenderOptions opt;
  opt.long_side_px = 400;
  ASSERT_TRUE(RenderVideo(r.env->map(), r.env->vehicle_params(), r.log, opt, mp4).ok());
  ASSERT_TRUE(fs::exists(mp4));
  EXPECT_GT(fs::file_size(mp4), 5000u);
  if (std::system("command -v ffprobe >/dev/null 2>&1") == 0) {
    const std::string cmd =
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
        "stream=nb_read_frames -of csv=p=0 '" +
        mp4 + "'";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    int frames = 0;
    ASSERT_EQ(std::fscanf(p, "%d", &frames), 1);
    pclose(p);
    EXPECT_EQ(frames, r.log.num_steps + 1);  // the reset state and every step
  }
}

TEST(Render, MissingFfmpegIsAClearError) {
  Recorded r = RecordEpisode("bottleneck", 5);
  RenderOptions opt;
  opt.ffmpeg = "/nonexistent/ffmpeg";
  const Status st = RenderVideo(r.env->map(), r.env->vehicle_params(), r.log, opt, "/tmp/x.mp4");
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("ffmpeg"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace copo::render
