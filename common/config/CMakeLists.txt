# The settings' ranges, read from the schema: no more than protobuf, so that the simulator
# and the learner check their settings with the same function as `copo train`.
add_library(copo_setting_ranges STATIC setting_ranges.cc)
target_include_directories(copo_setting_ranges PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(copo_setting_ranges PUBLIC copo_proto)
# Reading trial files and keys directories (configs are protobuf messages, docs/architecture.md).
add_library(copo_config STATIC trial_file.cc trial_settings.cc profiles.cc)
find_package(yaml-cpp REQUIRED)
target_link_libraries(copo_config PUBLIC copo_transport copo_proto copo_setting_ranges yaml-cpp)
# The settings profiles (common/config/profiles.h) of a build that is not installed.
target_compile_definitions(copo_config PRIVATE
                           COPO_SOURCE_PROFILES_DIR="${PROJECT_SOURCE_DIR}/profiles")
