# Training benchmark: examples/s of the crop forward+backward pass and the time of one hard
# negative mining pass, extrapolated to the issue's target run (a table, no Google Benchmark).
if(TARGET pcl_vote3deep_training)
  add_executable(training_benchmark ${CMAKE_CURRENT_LIST_DIR}/training_benchmark.cpp)
  target_compile_options(training_benchmark PRIVATE ${VOTE3DEEP_WARNINGS})
  target_link_libraries(training_benchmark PRIVATE pcl_vote3deep_training)
endif()
