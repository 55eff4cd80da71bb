# training: the paper's training procedure (examples, SGD, hard negative mining, validation,
# checkpoints) and its distribution over MPI processes (optional: MPI's C API when found).
# source_version.cpp (the git commit models record) is regenerated on every build.
add_custom_target(pcl_vote3deep_source_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/source_version.cpp -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/SourceVersion.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/source_version.cpp
  COMMENT "source version for model provenance (git describe)"
  VERBATIM)
vote3deep_add_module(training PRIVATE  # for the apps only: docs/architecture.md
  SOURCES
    sgd_optimizer.cpp
    hinge_loss.cpp
    class_box.cpp
    training_set.cpp
    crop_extractor.cpp
    dont_care_regions.cpp
    hard_negative_miner.cpp
    detection_validation.cpp
    training_curves.cpp
    trainer.cpp
    trainer_checkpoint.cpp
    trainer_logs.cpp
    trainer_json.cpp
    example_encoding.cpp
    mpi_communicator.cpp
    scan_views.cpp
    pseudo_labels.cpp
    self_trainer.cpp
    semantic_kitti_frames.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/source_version.cpp
  PUBLIC_DEPS pcl_vote3deep_engine pcl_vote3deep_detection pcl_vote3deep_evaluation
              pcl_vote3deep_simulation
              pcl_vote3deep_render pcl_vote3deep_kitti pcl_vote3deep_io OpenMP::OpenMP_CXX
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
add_dependencies(pcl_vote3deep_training pcl_vote3deep_source_version)
if(VOTE3DEEP_WITH_MPI AND MPI_CXX_FOUND)
  target_link_libraries(pcl_vote3deep_training PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pcl_vote3deep_training PRIVATE VOTE3DEEP_HAVE_MPI=1)
  set(VOTE3DEEP_TRAINING_MPI ON CACHE INTERNAL "training built with MPI")
else()
  set(VOTE3DEEP_TRAINING_MPI OFF CACHE INTERNAL "training built with MPI")
endif()
