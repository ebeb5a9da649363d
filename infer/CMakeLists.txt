add_executable(ddvnb-infer ddvnb_infer_main.cc)
target_link_libraries(ddvnb-infer PRIVATE ddvnb_core)
ddvnb_use_torch(ddvnb-infer)
