add_executable(ddvnb-train ddvnb_train_main.cc)
target_link_libraries(ddvnb-train PRIVATE ddvnb_core)
ddvnb_use_torch(ddvnb-train)
