# copo_microbench: Google Benchmark timings of the hot paths (a program, not a test).
find_package(benchmark CONFIG REQUIRED)
add_executable(copo_microbench microbench.cc)
target_link_libraries(copo_microbench PRIVATE copo_worker benchmark::benchmark)
