# ZeroMQ sockets carrying Envelopes, CURVE keys, and stream record / replay. The only
# module that touches ZeroMQ (docs/architecture.md, rules of the house).
find_package(Threads REQUIRED)
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)

add_library(copo_transport STATIC
  channel.cc
  keys.cc
  stream_file.cc
)
target_include_directories(copo_transport PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(copo_transport
  PUBLIC copo_proto copo_common copo_logging
  PRIVATE PkgConfig::ZMQ Threads::Threads)
