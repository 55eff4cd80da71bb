# Training tests.  The trainer tests run on simulated frames made by vote3deep_simulate once per
# ctest run (fixture training_sim_frames).
if(NOT TARGET pcl_vote3deep_training)
  return()
endif()
set(TRAINING_SIM_DIR ${CMAKE_BINARY_DIR}/test_tmp/training_sim)
add_executable(test_training test_optimizer.cpp test_examples.cpp test_trainer.cpp
                             test_training_curves.cpp)
target_compile_options(test_training PRIVATE ${VOTE3DEEP_WARNINGS})
target_compile_definitions(test_training PRIVATE
  VOTE3DEEP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  VOTE3DEEP_BINARY_DIR="${PROJECT_BINARY_DIR}"
  TRAINING_SIM_DIR="${TRAINING_SIM_DIR}")
target_include_directories(test_training PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(test_training PRIVATE pcl_vote3deep_training nlohmann_json::nlohmann_json GTest::gtest
  GTest::gtest_main)
gtest_discover_tests(test_training DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED training_sim_frames)

# Self-training on bundled frames only (no fixture): seconds.
add_executable(test_self_training test_self_training.cpp test_semantic_kitti_frames.cpp)
target_compile_options(test_self_training PRIVATE ${VOTE3DEEP_WARNINGS})
target_compile_definitions(test_self_training PRIVATE
  VOTE3DEEP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  VOTE3DEEP_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_include_directories(test_self_training PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(test_self_training PRIVATE pcl_vote3deep_training nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_self_training DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

if(TARGET vote3deep_simulate)
  add_test(NAME training_sim_frames
    COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=2
            $<TARGET_FILE:vote3deep_simulate> --out ${TRAINING_SIM_DIR}/train --frames 8 --seed 101 --overwrite
            --threads 2)
  add_test(NAME training_sim_frames_val
    COMMAND $<TARGET_FILE:vote3deep_simulate> --out ${TRAINING_SIM_DIR}/val --frames 4 --seed 202 --overwrite
            --threads 2)
  set_tests_properties(training_sim_frames training_sim_frames_val
    PROPERTIES FIXTURES_SETUP training_sim_frames)
endif()

# Bad data is reported before training, with exit status 1 and the file named.
if(TARGET vote3deep_train)
  vote3deep_add_app_test(NAME vote3deep_train_missing_data EXPECT fail
    COMMAND vote3deep_train --data ${CMAKE_CURRENT_BINARY_DIR}/no_such_folder
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample --out ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "no_such_folder: training data folder does not exist")
  vote3deep_add_app_test(NAME vote3deep_train_bad_weight EXPECT fail
    COMMAND vote3deep_train --data ${PROJECT_SOURCE_DIR}/data/kitti_sample:-2
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample --out ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "usage error: --data: bad sampling weight '-2'")
  vote3deep_add_app_test(NAME vote3deep_train_no_validation EXPECT fail
    COMMAND vote3deep_train --data ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --out ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "usage error: give a validation set")
  vote3deep_add_app_test(NAME vote3deep_train_class_without_examples EXPECT fail
    COMMAND vote3deep_train --data ${PROJECT_SOURCE_DIR}/data/kitti_sample --class Tram
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample --out ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "has no Tram labels")
  vote3deep_add_app_test(NAME vote3deep_train_no_checkpoint EXPECT fail
    COMMAND vote3deep_train --resume ${CMAKE_CURRENT_BINARY_DIR}/never_ran
    REGEX "no checkpoint to resume from")
  vote3deep_add_app_test(NAME vote3deep_train_missing_init_model EXPECT fail
    COMMAND vote3deep_train --init ${CMAKE_CURRENT_BINARY_DIR}/no_such.v3dmodel
            --data ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample --out ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "no_such.v3dmodel")
  vote3deep_add_app_test(NAME vote3deep_train_init_of_another_class EXPECT fail
    COMMAND vote3deep_train --init ${PROJECT_SOURCE_DIR}/data/models/pedestrian.v3dmodel
            --data ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample --out ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "pedestrian.v3dmodel detects Pedestrian, not Car")
  # Self-training: bad input is named, exit status 1 (2 for a usage error).
  set(empty_scans ${CMAKE_CURRENT_BINARY_DIR}/empty_scans)
  file(MAKE_DIRECTORY ${empty_scans})
  vote3deep_add_app_test(NAME vote3deep_train_unlabelled_without_init EXPECT 2
    COMMAND vote3deep_train ${PROJECT_SOURCE_DIR}/data/kitti_sample --unlabelled ${empty_scans}
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample -o ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "usage error: --unlabelled \\(self-training\\) starts from a trained model: give --init")
  vote3deep_add_app_test(NAME vote3deep_train_unlabelled_empty_folder EXPECT fail
    COMMAND vote3deep_train ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --init ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --unlabelled ${empty_scans}
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample -o ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "empty_scans: holds no point clouds")
  vote3deep_add_app_test(NAME vote3deep_train_unlabelled_model_of_another_class EXPECT fail
    COMMAND vote3deep_train ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --init ${PROJECT_SOURCE_DIR}/data/models/pedestrian.v3dmodel
            --unlabelled ${PROJECT_SOURCE_DIR}/data/kitti_sample/velodyne
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample -o ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "pedestrian.v3dmodel detects Pedestrian, not Car")
  vote3deep_add_app_test(NAME vote3deep_train_unlabelled_validation_frames EXPECT fail
    COMMAND vote3deep_train ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --init ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel
            --unlabelled ${PROJECT_SOURCE_DIR}/data/kitti_sample/velodyne
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample -o ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "000000.bin: the same cloud as validation frame .*validation frames are never pseudo-labelled")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/old_selftrain/selftrain.json "{}")
  vote3deep_add_app_test(NAME vote3deep_train_unlabelled_over_a_run EXPECT 2
    COMMAND vote3deep_train ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --init ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --unlabelled ${empty_scans}
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample
            -o ${CMAKE_CURRENT_BINARY_DIR}/old_selftrain
    REGEX "old_selftrain holds a training run already: continue it with --resume")
  vote3deep_add_app_test(NAME vote3deep_train_rounds_without_unlabelled EXPECT 2
    COMMAND vote3deep_train ${PROJECT_SOURCE_DIR}/data/kitti_sample --rounds 2
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample -o ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "usage error: --rounds goes with --unlabelled")
  vote3deep_add_app_test(NAME vote3deep_train_label_box_without_init EXPECT fail
    COMMAND vote3deep_train --label-box --data ${PROJECT_SOURCE_DIR}/data/kitti_sample
            --val-data ${PROJECT_SOURCE_DIR}/data/kitti_sample --out ${CMAKE_CURRENT_BINARY_DIR}/bad
    REGEX "usage error: --label-box goes with --init")
endif()

# MPI: 2 processes give the model of 1 process (to float rounding; see RunMpiTrainingTest.cmake).
if(VOTE3DEEP_TRAINING_MPI AND TARGET vote3deep_train AND MPIEXEC_EXECUTABLE)
  add_executable(compare_models compare_models.cpp)
  target_link_libraries(compare_models PRIVATE pcl_vote3deep_engine)
  add_test(NAME training_mpi_two_processes
    COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DTRAIN=$<TARGET_FILE:vote3deep_train>
            -DCOMPARE=$<TARGET_FILE:compare_models> -DSIM=${TRAINING_SIM_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_runs
            -P ${CMAKE_CURRENT_SOURCE_DIR}/RunMpiTrainingTest.cmake)
  set_tests_properties(training_mpi_two_processes PROPERTIES
    FIXTURES_REQUIRED training_sim_frames TIMEOUT 300
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()
