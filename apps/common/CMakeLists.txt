# vote3deep_app_common: what every app and benchmark shares and the library has no business
# with -- the top-level runner, exit codes, option parsing (app_common.h) and process memory.
# Static and internal: linked into the executables, never installed.
add_library(vote3deep_app_common STATIC process_memory.cpp)
target_compile_options(vote3deep_app_common PRIVATE ${VOTE3DEEP_WARNINGS})
target_include_directories(vote3deep_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vote3deep_app_common PUBLIC pcl_vote3deep_io Boost::program_options)
