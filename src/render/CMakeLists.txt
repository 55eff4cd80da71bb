# render: RGB rasters, PNG output (libpng), plots and bird's-eye views.  Every .cpp here joins.
file(GLOB VOTE3DEEP_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vote3deep_add_module(render
  SOURCES ${VOTE3DEEP_RENDER_SOURCES}
  PUBLIC_DEPS pcl_vote3deep_kitti
  PRIVATE_DEPS PNG::PNG)
