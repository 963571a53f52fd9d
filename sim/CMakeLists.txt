# Headless multi-agent traffic simulator on Bullet: no networking, no learning.
file(GLOB COPO_SCENARIO_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.cc)
add_library(copo_sim STATIC
  geometry.cc
  road_network.cc
  scenario.cc
  vehicle.cc
  raycast_vehicle.cc
  collision.cc
  lane_surfaces.cc
  lidar.cc
  env.cc
  episode_log.cc
  heuristic_driver.cc
  ${COPO_SCENARIO_SRCS}
)

target_link_libraries(copo_sim PUBLIC copo_common copo_proto copo_setting_ranges PkgConfig::BULLET)
