# Render tests: every test_*.cpp in this folder joins the one test_render executable.
file(GLOB VOTE3DEEP_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
vote3deep_add_gtest(test_render
  SOURCES ${VOTE3DEEP_RENDER_TESTS}
  LIBS pcl_vote3deep_render pcl_vote3deep_io)
