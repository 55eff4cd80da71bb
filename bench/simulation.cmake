# Simulation benchmarks: frames per second of the HDL-64E simulator (one core).
if(TARGET pcl_vote3deep_simulation AND TARGET benchmark::benchmark)
  add_executable(simulation_benchmark ${CMAKE_CURRENT_LIST_DIR}/simulation_benchmark.cpp)
  target_compile_options(simulation_benchmark PRIVATE ${VOTE3DEEP_WARNINGS})
  target_link_libraries(simulation_benchmark PRIVATE pcl_vote3deep_simulation benchmark::benchmark)
endif()
