find_package(OpenIGTLink REQUIRED)
ddvnb_add_tests(ddvnb_stream_tests
  SOURCES igtl_sender_test.cc live_feed_test.cc
  LIBS ddvnb_stream ${OpenIGTLink_LIBRARIES})
# The test plays the receiver with OpenIGTLink's own server socket and message classes.
target_include_directories(ddvnb_stream_tests SYSTEM PRIVATE ${OpenIGTLink_INCLUDE_DIRS})
