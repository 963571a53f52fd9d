# Every process's log lines (log.h), spdlog underneath. Header-only: only log.cc includes it,
# and the package then depends on libfmt alone, not on libspdlog's fmt-ABI virtual package.
find_package(spdlog CONFIG REQUIRED)
add_library(copo_logging STATIC log.cc)
target_include_directories(copo_logging PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(copo_logging PRIVATE spdlog::spdlog_header_only)
