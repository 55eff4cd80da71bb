# Engine: sparse grid, voting convolution, networks, model files.  Plain C++ + Eigen, no PCL.
vote3deep_add_module(engine
  SOURCES
    sparse_feature_grid.cpp
  PUBLIC_DEPS Eigen3::Eigen OpenMP::OpenMP_CXX)
