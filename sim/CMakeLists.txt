add_executable(ddvnb-sim ddvnb_sim_main.cc)
target_link_libraries(ddvnb-sim PRIVATE ddvnb_core)
