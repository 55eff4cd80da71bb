# Render tests: every test_*.cpp in this folder joins the one test_render executable.
file(GLOB VOTE3DEEP_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
vote3deep_add_gtest(test_render
  SOURCES ${VOTE3DEEP_RENDER_TESTS}
  LIBS pcl_vote3deep_render pcl_vote3deep_io)

# The vote3deep_bev app: a PNG of a bundled frame with its labels, and clear errors.
if(TARGET vote3deep_bev)
  vote3deep_add_app_test(NAME vote3deep_bev_sample_frame EXPECT pass
    COMMAND vote3deep_bev --out ${CMAKE_CURRENT_BINARY_DIR}/bev_000000.png
            ${PROJECT_SOURCE_DIR}/data/kitti_sample:000000
    OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/bev_000000.png)
  vote3deep_add_app_test(NAME vote3deep_bev_missing_frame EXPECT fail
    COMMAND vote3deep_bev --out ${CMAKE_CURRENT_BINARY_DIR}/bev_missing.png
            ${PROJECT_SOURCE_DIR}/data/kitti_sample:999999
    REGEX "999999")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/truncated.bin "0123456789")
  vote3deep_add_app_test(NAME vote3deep_bev_bad_cloud EXPECT fail
    COMMAND vote3deep_bev --out ${CMAKE_CURRENT_BINARY_DIR}/bev_bad.png
            ${CMAKE_CURRENT_BINARY_DIR}/truncated.bin
    REGEX "truncated.bin.*(16|multiple)")
endif()

# The vote3deep_plot app (the report's study plots): a chart from a JSON description, and clear
# errors for a description that is not one.
if(TARGET vote3deep_plot)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/plot_ok.json
       "{\"title\": \"t\", \"series\": [{\"label\": \"Model A\", \"x\": [8, 16, 32], \"y\": [1.5, null, 3]}]}")
  vote3deep_add_app_test(NAME vote3deep_plot_chart EXPECT pass
    COMMAND vote3deep_plot --spec ${CMAKE_CURRENT_BINARY_DIR}/plot_ok.json
            --out ${CMAKE_CURRENT_BINARY_DIR}/plot_ok.png
    OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/plot_ok.png)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/plot_uneven.json
       "{\"series\": [{\"x\": [8, 16], \"y\": [1]}]}")
  vote3deep_add_app_test(NAME vote3deep_plot_uneven_series EXPECT fail
    COMMAND vote3deep_plot --spec ${CMAKE_CURRENT_BINARY_DIR}/plot_uneven.json
            --out ${CMAKE_CURRENT_BINARY_DIR}/plot_uneven.png
    REGEX "plot_uneven.json.*differ in length")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/plot_junk.json "{\"series\": [")
  vote3deep_add_app_test(NAME vote3deep_plot_bad_json EXPECT fail
    COMMAND vote3deep_plot --spec ${CMAKE_CURRENT_BINARY_DIR}/plot_junk.json
            --out ${CMAKE_CURRENT_BINARY_DIR}/plot_junk.png
    REGEX "plot_junk.json.*not valid JSON")
endif()
