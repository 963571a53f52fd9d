# The wire and config schema (docs/architecture.md: one place for every message and config).
set(COPO_PROTOS options.proto env_config.proto algorithm_config.proto nn.proto messages.proto)
protobuf_generate_cpp(COPO_PROTO_SRCS COPO_PROTO_HDRS ${COPO_PROTOS})
add_library(copo_proto STATIC ${COPO_PROTO_SRCS})
target_include_directories(copo_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${Protobuf_INCLUDE_DIRS})
target_link_libraries(copo_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to keep warning-clean.
target_compile_options(copo_proto PRIVATE -w)
