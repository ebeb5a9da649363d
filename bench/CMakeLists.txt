# Benchmarks print the figures that docs/performance.md quotes; scripts/bench.sh runs them all.
find_package(benchmark REQUIRED)
add_executable(ddvnb_sim_bench sim_bench.cc)
target_link_libraries(ddvnb_sim_bench PRIVATE ddvnb_sim benchmark::benchmark)
