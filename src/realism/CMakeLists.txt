# realism: how alike two sets of frames are (real, simulated or hybrid) -- RealismStatistics
# (points, ground, reflectance, points per object), SimToRealStatistics (what a network trained on
# simulated frames sees differently: cells, features, a logistic-regression classifier's AUC) and
# that classifier; one interface for both (frame_set_statistics.h).  Above simulation (its ground
# estimator); the AUC comes from evaluation.
if(NOT TARGET pcl_vote3deep_simulation)
  return()
endif()
vote3deep_add_module(realism PRIVATE  # for the apps only: docs/architecture.md
  SOURCES
    realism_statistics.cpp
    sim_to_real_statistics.cpp
    logistic_regression.cpp
  PUBLIC_DEPS pcl_vote3deep_simulation pcl_vote3deep_kitti pcl_vote3deep_features Eigen3::Eigen
  PRIVATE_DEPS pcl_vote3deep_evaluation)
