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

ddvnb_app_help_test(ddvnb-sim airway ct-surface centerline-eval path render dataset)
if(DDVNB_WITH_TORCH)
  ddvnb_app_help_test(ddvnb-train pose depth)
  ddvnb_app_help_test(ddvnb-infer depth track eval depth-eval)
endif()

add_test(NAME goals.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/goals_test.sh)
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
  add_test(NAME choose-epoch.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/choose_epoch_test.sh
                                         $<TARGET_FILE:ddvnb-sim> $<TARGET_FILE:ddvnb-train> $<TARGET_FILE:ddvnb-infer>
                                         ${PROJECT_SOURCE_DIR})
endif()
