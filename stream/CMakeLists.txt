# OpenIGTLink (Debian's libopenigtlink-dev) ships a config file with plain variables, not an imported target.
find_package(OpenIGTLink REQUIRED)

add_library(ddvnb_stream igtl_sender.cc live_feed.cc)
target_include_directories(ddvnb_stream SYSTEM PRIVATE ${OpenIGTLink_INCLUDE_DIRS})
target_link_directories(ddvnb_stream PUBLIC ${OpenIGTLink_LIBRARY_DIRS})
target_link_libraries(ddvnb_stream PUBLIC ddvnb_core PRIVATE ${OpenIGTLink_LIBRARIES})
