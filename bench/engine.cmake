# Benchmarks of the engine module: vote3deep_bench (engine vs dense reference, libtorch Conv3d
# and Open3D SparseConv on real KITTI frames).  libtorch and Open3D are optional: each is built
# when found, otherwise the bench says why it is missing.
if(NOT (TARGET pcl_vote3deep_engine AND TARGET pcl_vote3deep_io AND TARGET pcl_vote3deep_features))
  message(STATUS "vote3deep_bench: skipped (needs the engine, io and features modules)")
  return()
endif()

add_executable(vote3deep_bench
  ${CMAKE_CURRENT_LIST_DIR}/vote3deep_bench.cpp
  ${CMAKE_CURRENT_LIST_DIR}/layer_baselines.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dense_reference_conv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/peak_flops.cpp)
target_compile_options(vote3deep_bench PRIVATE ${VOTE3DEEP_WARNINGS})
target_compile_definitions(vote3deep_bench PRIVATE
  VOTE3DEEP_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/data/kitti_sample")
target_link_libraries(vote3deep_bench PRIVATE pcl_vote3deep vote3deep_app_common
  nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
set_target_properties(vote3deep_bench PROPERTIES INSTALL_RPATH
  "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../${VOTE3DEEP_INSTALL_PRIVATE_LIBDIR}")
install(TARGETS vote3deep_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

# ---- optional baseline: libtorch (Debian libtorch-dev) --------------------------------------
# torch's headers and ABI flags stay in torch_baseline.cpp, a separate static library.
option(VOTE3DEEP_BENCH_WITH_TORCH "Build the libtorch Conv3d baseline when Torch is found" ON)
set(_v3d_torch_why "")
if(VOTE3DEEP_BENCH_WITH_TORCH)
  find_package(Torch QUIET)
  if(Torch_FOUND OR TORCH_FOUND)
    add_library(vote3deep_bench_torch STATIC ${CMAKE_CURRENT_LIST_DIR}/torch_baseline.cpp)
    target_compile_options(vote3deep_bench_torch PRIVATE ${VOTE3DEEP_WARNINGS})
    target_link_libraries(vote3deep_bench_torch PUBLIC ${TORCH_LIBRARIES})
    target_compile_definitions(vote3deep_bench PRIVATE VOTE3DEEP_BENCH_HAVE_TORCH=1)
    target_link_libraries(vote3deep_bench PRIVATE vote3deep_bench_torch)
    message(STATUS "vote3deep_bench: libtorch baseline enabled (${TORCH_LIBRARY})")
  else()
    set(_v3d_torch_why "find_package(Torch) failed: install libtorch-dev or set Torch_DIR")
  endif()
else()
  set(_v3d_torch_why "disabled with -DVOTE3DEEP_BENCH_WITH_TORCH=OFF")
endif()
if(_v3d_torch_why)
  message(STATUS "vote3deep_bench: libtorch baseline not built: ${_v3d_torch_why}")
  target_compile_definitions(vote3deep_bench PRIVATE VOTE3DEEP_BENCH_TORCH_MISSING="${_v3d_torch_why}")
endif()

# ---- optional baseline: Open3D SparseConv (Debian libopen3d-dev, header-only kernel + TBB) ---
# Compiled for AVX-512 (like the engine's wide kernels) into its own shared library with hidden
# symbols, so its Eigen instantiations never mix with the baseline-ISA Eigen code of PCL users.
option(VOTE3DEEP_BENCH_WITH_OPEN3D "Build the Open3D SparseConv baseline when found" ON)
set(_v3d_o3d_why "")
if(VOTE3DEEP_BENCH_WITH_OPEN3D)
  find_path(VOTE3DEEP_OPEN3D_INCLUDE_DIR open3d/ml/impl/sparse_conv/SparseConv.h)
  find_package(TBB QUIET)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=x86-64-v4 VOTE3DEEP_HAVE_MARCH_V4)
  if(NOT VOTE3DEEP_OPEN3D_INCLUDE_DIR)
    set(_v3d_o3d_why "open3d/ml/impl/sparse_conv/SparseConv.h not found: install libopen3d-dev")
  elseif(NOT TBB_FOUND)
    set(_v3d_o3d_why "TBB not found (Open3D's CPU kernel needs tbb/parallel_for.h): install libtbb-dev")
  else()
    add_library(vote3deep_bench_open3d SHARED ${CMAKE_CURRENT_LIST_DIR}/open3d_baseline.cpp)
    target_include_directories(vote3deep_bench_open3d PRIVATE ${VOTE3DEEP_OPEN3D_INCLUDE_DIR})
    target_link_libraries(vote3deep_bench_open3d PRIVATE TBB::tbb Eigen3::Eigen)
    # -Wno-maybe-uninitialized: GCC 12 false positive inside Eigen's AVX-512 ploadquad.
    target_compile_options(vote3deep_bench_open3d PRIVATE ${VOTE3DEEP_WARNINGS} -Wno-maybe-uninitialized)
    if(VOTE3DEEP_HAVE_MARCH_V4)
      target_compile_options(vote3deep_bench_open3d PRIVATE -march=x86-64-v4)
    endif()
    set_target_properties(vote3deep_bench_open3d PROPERTIES
      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
    target_link_options(vote3deep_bench_open3d PRIVATE -Wl,-Bsymbolic)
    target_compile_definitions(vote3deep_bench PRIVATE VOTE3DEEP_BENCH_HAVE_OPEN3D=1
      VOTE3DEEP_BENCH_OPEN3D_HEADER="${VOTE3DEEP_OPEN3D_INCLUDE_DIR}/open3d/ml/impl/sparse_conv/SparseConv.h")
    target_link_libraries(vote3deep_bench PRIVATE vote3deep_bench_open3d)
    # A private library of the tools package (beside training's, found by the bench's RUNPATH):
    # no SONAME package, no ldconfig.
    install(TARGETS vote3deep_bench_open3d LIBRARY DESTINATION ${VOTE3DEEP_INSTALL_PRIVATE_LIBDIR}
            COMPONENT tools NAMELINK_SKIP)
    message(STATUS "vote3deep_bench: Open3D SparseConv baseline enabled (${VOTE3DEEP_OPEN3D_INCLUDE_DIR})")
  endif()
else()
  set(_v3d_o3d_why "disabled with -DVOTE3DEEP_BENCH_WITH_OPEN3D=OFF")
endif()
if(_v3d_o3d_why)
  message(STATUS "vote3deep_bench: Open3D baseline not built: ${_v3d_o3d_why}")
  target_compile_definitions(vote3deep_bench PRIVATE VOTE3DEEP_BENCH_OPEN3D_MISSING="${_v3d_o3d_why}")
endif()

# ---- CI smoke run -------------------------------------------------------------------------
if(VOTE3DEEP_BUILD_TESTS)
  enable_testing()
  add_test(NAME bench_smoke COMMAND vote3deep_bench --quick --threads 1,2)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 120 LABELS bench)
  # The equality checks must be able to fail: perturbed baseline weights -> the mismatch error.
  vote3deep_add_app_test(NAME bench_detects_mismatch EXPECT fail
    COMMAND vote3deep_bench --quick --threads 1 --cases a --inject-mismatch 0.001
    REGEX "output differs from SparseVotingConvolution")
  set_tests_properties(bench_detects_mismatch PROPERTIES TIMEOUT 120 LABELS bench)
endif()
