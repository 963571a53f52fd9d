# Every process's log lines (log.h), spdlog underneath.
find_package(spdlog CONFIG REQUIRED)
add_library(copo_logging STATIC log.cc)
target_include_directories(copo_logging PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(copo_logging PRIVATE spdlog::spdlog)
