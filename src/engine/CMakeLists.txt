# Engine: sparse grid, voting convolution, networks, model files.  Plain C++ + Eigen, no PCL.
set(VOTE3DEEP_ENGINE_SOURCES
  sparse_feature_grid.cpp
  sparse_voting_convolution.cpp
  voting_kernels_generic.cpp
  network.cpp
  model_description.cpp
  paper_models.cpp
  hinge_loss.cpp
  model_file.cpp)
# The AVX-512 voting kernel lives in its own translation unit (raw pointers, no Eigen), compiled
# with AVX-512 flags and only called after a run-time CPU check; everything else stays baseline.
set(VOTE3DEEP_ENGINE_AVX512 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64" AND
   CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(VOTE3DEEP_ENGINE_AVX512 ON)
  list(APPEND VOTE3DEEP_ENGINE_SOURCES voting_kernels_avx512.cpp)
  set_source_files_properties(voting_kernels_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512bw;-mavx512dq;-mavx2;-mfma")
endif()
vote3deep_add_module(engine
  SOURCES ${VOTE3DEEP_ENGINE_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE_DEPS nlohmann_json::nlohmann_json ZLIB::ZLIB)
if(VOTE3DEEP_ENGINE_AVX512)
  target_compile_definitions(pcl_vote3deep_engine PRIVATE VOTE3DEEP_HAVE_AVX512_KERNELS=1)
endif()
