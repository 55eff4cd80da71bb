# Realism tests: the statistics on constructed and real frames, the classifier and its AUC.
if(NOT TARGET pcl_vote3deep_realism)
  return()
endif()
vote3deep_add_gtest(test_realism
  SOURCES test_realism.cpp test_sim_to_real.cpp
  LIBS pcl_vote3deep_realism pcl_vote3deep_evaluation)
