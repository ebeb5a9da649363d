# libFuzzer targets of the loaders (-DDDVNB_FUZZ=ON with clang; scripts/test.sh builds them in build-fuzz). Each
# is a ctest test that runs a fixed number of inputs from a fixed seed, starting from its corpus in
# tests/fuzz/corpus/<name>: bounded in time and the same run every time.
set(DDVNB_FUZZ_RUNS 20000 CACHE STRING "Inputs each fuzz test tries")
function(ddvnb_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE ${ARG_LIBS})
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  # New inputs go to the first folder, in the build: the corpus in the source tree is only read.
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  file(MAKE_DIRECTORY ${found})
  add_test(NAME fuzz.${name}
           COMMAND ${name}_fuzz -seed=1 -runs=${DDVNB_FUZZ_RUNS} -max_len=4096 -timeout=10 -rss_limit_mb=2048
                   ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endfunction()

ddvnb_add_fuzzer(tum LIBS ddvnb_core)
ddvnb_add_fuzzer(camera_yaml LIBS ddvnb_core)
ddvnb_add_fuzzer(branch_csv LIBS ddvnb_sim)
ddvnb_add_fuzzer(mesh_header LIBS ddvnb_sim)
ddvnb_add_fuzzer(airway_import LIBS ddvnb_sim)
