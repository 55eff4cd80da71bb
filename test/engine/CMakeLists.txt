# Engine tests: the whole suite runs in a few seconds.
vote3deep_add_gtest(test_engine
  SOURCES test_sparse_voting_convolution.cpp test_gradients.cpp test_network.cpp
          test_model_file.cpp
  LIBS pcl_vote3deep_engine nlohmann_json::nlohmann_json)
