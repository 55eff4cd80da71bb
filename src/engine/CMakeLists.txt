# Engine: sparse grid, voting convolution, networks, model files.  Plain C++ + Eigen, no PCL
# (geometry for pi and angles).
set(VOTE3DEEP_ENGINE_SOURCES
  sparse_feature_grid.cpp
  sparse_voting_convolution.cpp
  score_bound.cpp
  voting_kernels_generic.cpp
  network.cpp
  shared_first_layer.cpp
  model_description.cpp
  paper_models.cpp
  model_file.cpp
  bundled_model_directory.cpp)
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
  PUBLIC_DEPS pcl_vote3deep_geometry pcl_vote3deep_common Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE_DEPS nlohmann_json::nlohmann_json ZLIB::ZLIB)
# bundledModelDirectory(): the installed models relative to the installed library (and to the
# apps, for a static build), so a relocated install tree finds its own; in the build tree the
# source tree's models.
file(RELATIVE_PATH VOTE3DEEP_LIBDIR_TO_MODELS ${CMAKE_INSTALL_FULL_LIBDIR}
     ${CMAKE_INSTALL_PREFIX}/${VOTE3DEEP_INSTALL_MODELDIR})
file(RELATIVE_PATH VOTE3DEEP_BINDIR_TO_MODELS ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${VOTE3DEEP_INSTALL_MODELDIR})
set_source_files_properties(bundled_model_directory.cpp PROPERTIES COMPILE_DEFINITIONS
  "VOTE3DEEP_LIBDIR_TO_MODELS=\"${VOTE3DEEP_LIBDIR_TO_MODELS}\";VOTE3DEEP_BINDIR_TO_MODELS=\"${VOTE3DEEP_BINDIR_TO_MODELS}\";VOTE3DEEP_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";VOTE3DEEP_SOURCE_MODEL_DIR=\"${PROJECT_SOURCE_DIR}/data/models\"")
target_link_libraries(pcl_vote3deep_engine PRIVATE ${CMAKE_DL_LIBS})
if(VOTE3DEEP_ENGINE_AVX512)
  target_compile_definitions(pcl_vote3deep_engine PRIVATE VOTE3DEEP_HAVE_AVX512_KERNELS=1)
endif()
