# Engine tests: the whole suite runs in a few seconds.
vote3deep_add_gtest(test_engine
  SOURCES test_sparse_voting_convolution.cpp test_gradients.cpp test_network.cpp
          test_model_file.cpp
  LIBS pcl_vote3deep_engine nlohmann_json::nlohmann_json)

# The vote3deep_model app: shows a bundled model, writes copies with another threshold or
# orientation count (which the app then shows), refuses a bad count, and names a file that is not
# a model.
if(TARGET vote3deep_model)
  vote3deep_add_app_test(NAME vote3deep_model_show EXPECT pass
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel
    REGEX "class Car.*reported box")
  vote3deep_add_app_test(NAME vote3deep_model_set_threshold EXPECT pass
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-threshold 1.25
            --out ${CMAKE_CURRENT_BINARY_DIR}/car_t.v3dmodel --note test
    OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/car_t.v3dmodel)
  vote3deep_add_app_test(NAME vote3deep_model_show_copy EXPECT pass
    COMMAND vote3deep_model ${CMAKE_CURRENT_BINARY_DIR}/car_t.v3dmodel
    REGEX "score threshold 1.25.*edits")
  set_tests_properties(vote3deep_model_show_copy PROPERTIES DEPENDS vote3deep_model_set_threshold)
  vote3deep_add_app_test(NAME vote3deep_model_set_bins EXPECT pass
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-bins 3
            --out ${CMAKE_CURRENT_BINARY_DIR}/car_b.v3dmodel --note test
    OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/car_b.v3dmodel)
  vote3deep_add_app_test(NAME vote3deep_model_show_bins EXPECT pass
    COMMAND vote3deep_model ${CMAKE_CURRENT_BINARY_DIR}/car_b.v3dmodel
    REGEX "3 orientation bins.*orientation_bins [0-9]+ -> 3: test")
  set_tests_properties(vote3deep_model_show_bins PROPERTIES DEPENDS vote3deep_model_set_bins)
  vote3deep_add_app_test(NAME vote3deep_model_bad_bins EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-bins 0
            --out ${CMAKE_CURRENT_BINARY_DIR}/car_b0.v3dmodel
    REGEX "--set-bins")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/not_a_model.v3dmodel "V3DMODEL but not really")
  vote3deep_add_app_test(NAME vote3deep_model_bad_file EXPECT fail
    COMMAND vote3deep_model ${CMAKE_CURRENT_BINARY_DIR}/not_a_model.v3dmodel
    REGEX "not_a_model.v3dmodel")
endif()
