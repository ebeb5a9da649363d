# Benchmarks print the figures that docs/performance.md quotes; scripts/bench.sh runs them all.
find_package(benchmark REQUIRED)
add_executable(ddvnb_sim_bench sim_bench.cc)
target_link_libraries(ddvnb_sim_bench PRIVATE ddvnb_sim benchmark::benchmark)

if(DDVNB_WITH_TORCH)
  add_executable(ddvnb_nets_bench nets_bench.cc)
  target_link_libraries(ddvnb_nets_bench PRIVATE ddvnb_losses ddvnb_nets benchmark::benchmark)
  target_compile_definitions(ddvnb_nets_bench PRIVATE DDVNB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ddvnb_use_torch(ddvnb_nets_bench)
endif()

if(DDVNB_WITH_TORCH)
  add_executable(ddvnb_infer_bench infer_bench.cc)
  target_link_libraries(ddvnb_infer_bench PRIVATE ddvnb_infer benchmark::benchmark)
  target_compile_definitions(ddvnb_infer_bench PRIVATE DDVNB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ddvnb_use_torch(ddvnb_infer_bench)
endif()
