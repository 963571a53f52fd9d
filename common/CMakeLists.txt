# Shared by every process: status, rng, hashing (later: nn, transport, config).
add_library(copo_common INTERFACE)
target_include_directories(copo_common INTERFACE ${CMAKE_SOURCE_DIR})
