# Each app's --help lists the contract's subcommands; an unimplemented subcommand or a bad flag exits non-zero.
function(ddvnb_app_help_test app)
  add_test(NAME ${app}.help COMMAND ${app} --help)
  string(REPLACE ";" ".*" pattern "${ARGN}")
  set_tests_properties(${app}.help PROPERTIES PASS_REGULAR_EXPRESSION "${pattern}")
  add_test(NAME ${app}.bad_flag COMMAND ${app} --no-such-flag)
  set_tests_properties(${app}.bad_flag PROPERTIES WILL_FAIL TRUE)
  add_test(NAME ${app}.no_subcommand COMMAND ${app})
  set_tests_properties(${app}.no_subcommand PROPERTIES WILL_FAIL TRUE)
endfunction()

ddvnb_app_help_test(ddvnb-sim airway ct-surface centerline-eval path render video dataset)
# The OpenIGTLink authors' receiver (Debian's openigtlink-examples), built from where Debian puts its source, for
# the streaming test: the tracker's messages read by code this project did not write.
set(DDVNB_IGTL_RECEIVER_SOURCE /usr/share/doc/openigtlink-examples/examples/Receiver/ReceiveServer.cxx
    CACHE FILEPATH "OpenIGTLink's ReceiveServer example (package openigtlink-examples)")
if(DDVNB_WITH_TORCH)
  if(NOT EXISTS ${DDVNB_IGTL_RECEIVER_SOURCE})
    message(FATAL_ERROR "${DDVNB_IGTL_RECEIVER_SOURCE} is missing: apt-get install openigtlink-examples "
                        "(scripts/install-deps.sh), or set DDVNB_IGTL_RECEIVER_SOURCE")
  endif()
  find_package(OpenIGTLink REQUIRED)
  add_executable(igtl_receive_server ${DDVNB_IGTL_RECEIVER_SOURCE})
  target_include_directories(igtl_receive_server SYSTEM PRIVATE ${OpenIGTLink_INCLUDE_DIRS})
  target_link_directories(igtl_receive_server PRIVATE ${OpenIGTLink_LIBRARY_DIRS})
  target_link_libraries(igtl_receive_server PRIVATE ${OpenIGTLink_LIBRARIES})
  target_compile_options(igtl_receive_server PRIVATE -w)  # their code, as it ships
  add_test(NAME live.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live_test.sh $<TARGET_FILE:ddvnb-sim>
                                 $<TARGET_FILE:ddvnb-infer> $<TARGET_FILE:igtl_receive_server>
                                 ${PROJECT_SOURCE_DIR}/configs/lite/track.yaml)
  add_test(NAME live_feed.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live_feed_test.sh $<TARGET_FILE:ddvnb-sim>
                                      $<TARGET_FILE:ddvnb-infer> ${PROJECT_SOURCE_DIR}/configs/lite/track-flow.yaml
                                      ${PROJECT_SOURCE_DIR}/weights/lite)
  add_test(NAME markups.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/markups_test.sh $<TARGET_FILE:ddvnb-sim>
                                    $<TARGET_FILE:ddvnb-infer> ${PROJECT_SOURCE_DIR}/configs/lite/track.yaml
                                    ${PROJECT_SOURCE_DIR}/../shared/peers/slicer/markups-schema-v1.0.3.json)
endif()

if(DDVNB_WITH_TORCH)
  ddvnb_app_help_test(ddvnb-train pose depth)
  ddvnb_app_help_test(ddvnb-infer depth track eval ego-eval start-eval plot depth-eval)
endif()

add_test(NAME goals.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/goals_test.sh)
add_test(NAME confidence.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/confidence_test.sh)
add_test(NAME tracking_lib.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tracking_lib_test.sh)
add_test(NAME reproduce_env.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_env_test.sh)
add_test(NAME ddvnb-sim.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh $<TARGET_FILE:ddvnb-sim>)
if(DDVNB_WITH_TORCH)
  add_test(NAME ddvnb-infer.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/infer_cli_test.sh $<TARGET_FILE:ddvnb-sim>
                                        $<TARGET_FILE:ddvnb-infer> ${PROJECT_SOURCE_DIR}/configs/lite/track.yaml
                                        ${PROJECT_SOURCE_DIR}/weights/lite)
endif()
if(DDVNB_WITH_TORCH)
  add_test(NAME ddvnb-train.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_cli_test.sh $<TARGET_FILE:ddvnb-train>
                                        ${PROJECT_SOURCE_DIR})
  add_test(NAME train_dist.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_dist_test.sh $<TARGET_FILE:ddvnb-sim>
                                       $<TARGET_FILE:ddvnb-train> ${PROJECT_SOURCE_DIR})
  add_test(NAME choose-epoch.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/choose_epoch_test.sh
                                         $<TARGET_FILE:ddvnb-sim> $<TARGET_FILE:ddvnb-train> $<TARGET_FILE:ddvnb-infer>
                                         ${PROJECT_SOURCE_DIR})
endif()
