# Top-down pictures and videos of recorded episodes (Cairo; videos through ffmpeg).
add_library(copo_render STATIC
  render.cc
)

target_link_libraries(copo_render PUBLIC copo_sim PRIVATE PkgConfig::CAIRO)
