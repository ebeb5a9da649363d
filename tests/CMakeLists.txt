find_package(GTest REQUIRED)
include(GoogleTest)

add_library(ddvnb_test_main STATIC test_main.cc)
target_link_libraries(ddvnb_test_main PUBLIC GTest::gtest GTest::gmock ddvnb_core)

# One test executable per library folder; each file is one unit's tests.
function(ddvnb_add_tests name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ddvnb_test_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE DDVNB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
if(DDVNB_WITH_TORCH)
  add_subdirectory(nets)
  add_subdirectory(losses)
  add_subdirectory(infer)
  add_subdirectory(train)
endif()
add_subdirectory(apps)
