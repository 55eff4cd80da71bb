# Benchmarks: one fragment per module (bench/<module>.cmake), so modules stay independent.
file(GLOB VOTE3DEEP_BENCH_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${VOTE3DEEP_BENCH_FRAGMENTS})
  include(${f})
endforeach()
