# Simulation tests: every test_*.cpp in this folder joins the one test_simulation executable.
if(NOT TARGET pcl_vote3deep_simulation)
  return()
endif()
file(GLOB VOTE3DEEP_SIMULATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
vote3deep_add_gtest(test_simulation
  SOURCES ${VOTE3DEEP_SIMULATION_TESTS}
  LIBS pcl_vote3deep_simulation pcl_vote3deep_io)

# The app reports a bad --config clearly and exits non-zero.
if(TARGET vote3deep_simulate)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_simulation_config.json "{\"scene\": {\"nonsense\": 1}}")
  vote3deep_add_app_test(NAME vote3deep_simulate_bad_config EXPECT fail
    COMMAND vote3deep_simulate --out ${CMAKE_CURRENT_BINARY_DIR}/bad_config_out --frames 1
            --config ${CMAKE_CURRENT_BINARY_DIR}/bad_simulation_config.json
    REGEX "error: .*bad_simulation_config.json: SimulationConfig: unknown key 'scene.nonsense'")
  vote3deep_add_app_test(NAME vote3deep_simulate_bad_background EXPECT fail
    COMMAND vote3deep_simulate --out ${CMAKE_CURRENT_BINARY_DIR}/bad_background_out --frames 1
            --background ${CMAKE_CURRENT_BINARY_DIR}/no_such_folder
    REGEX "no_such_folder")
endif()
