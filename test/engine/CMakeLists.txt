# Engine tests: the whole suite runs in a few seconds.
vote3deep_add_gtest(test_engine
  SOURCES test_sparse_voting_convolution.cpp test_score_bound.cpp test_score_search.cpp test_gradients.cpp
          test_shared_first_layer.cpp
          test_network.cpp
          test_model_file.cpp test_bundled_model_directory.cpp
  LIBS pcl_vote3deep_engine pcl_vote3deep_training nlohmann_json::nlohmann_json)

# The vote3deep_model app: shows a bundled model (a short summary; --provenance: the history as a
# tree -- the summary's expectation changed on purpose when the provenance JSON gave way to one
# line), writes copies with another threshold,
# orientation count, reported box, refinement or box-fit size prior (which the app then shows),
# refuses a bad count, box, refinement or prior, and names a file that is not a model.
if(TARGET vote3deep_model)
  vote3deep_add_app_test(NAME vote3deep_model_show EXPECT pass
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel
    REGEX "class Car.*reported box.*refinement after NMS: box_fit, size prior 3.88/0.41 x 1.63/0.13 x 1.53/0.13 m.*provenance: vote3deep_train \\(source [^)]+\\), 340 training frames, 2046 positives, best epoch 5 of 20, fine-tuned from a model of 3 training runs\n  edits: [0-9]+, the last: "
    NOT_REGEX "[{}]")
  # --provenance: the history as an indented tree, nested provenance texts unnested (no JSON
  # escapes), the models fine-tuned from indented below the run that used them.
  vote3deep_add_app_test(NAME vote3deep_model_provenance EXPECT pass
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --provenance
    REGEX "provenance\n  best_epoch: 5\n.*\n  init_model_provenance:\n    best_epoch: 15\n.*\n    init_model_provenance:\n      best_epoch: 5\n.*\n      init_model_provenance:\n        best_epoch: 55\n.*\n  options:\n    batch_size: 16\n    cell_size: 0.2\n"
    NOT_REGEX "\\\\\"|[{]")
  # -m / FILE take a model file or a vote3deep_train run folder (its best model, beside last and
  # another model of the same class).
  set(_run ${CMAKE_CURRENT_BINARY_DIR}/run_folder)
  file(MAKE_DIRECTORY ${_run})
  configure_file(${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel ${_run}/best.v3dmodel COPYONLY)
  configure_file(${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel ${_run}/last.v3dmodel COPYONLY)
  vote3deep_add_app_test(NAME vote3deep_model_run_folder EXPECT pass
    COMMAND vote3deep_model ${_run}
    REGEX "run_folder/best.v3dmodel\n  class Car")
  if(TARGET vote3deep_detect)
    foreach(m "file|${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel" "run_folder|${_run}")
      string(REPLACE "|" ";" m "${m}")
      list(GET m 0 what)
      list(GET m 1 path)
      vote3deep_add_app_test(NAME vote3deep_detect_models_${what} EXPECT pass
        COMMAND vote3deep_detect ${PROJECT_SOURCE_DIR}/data/kitti_sample/velodyne/000001.bin
                -m ${path} --overwrite -o ${CMAKE_CURRENT_BINARY_DIR}/detect_models_${what}
        REGEX "frames: 1 detected.*classes Car, ")
    endforeach()
  endif()
  vote3deep_add_app_test(NAME vote3deep_model_provenance_with_edit EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --provenance
            --set-bins 3 -o ${CMAKE_CURRENT_BINARY_DIR}/car_pe.v3dmodel
    REGEX "--provenance only shows")
  # Each edit: write a copy with it, then show the copy (the new value and the recorded edit).
  foreach(edit "threshold|--set-threshold|1.25|score threshold 1.25.*edits"
               "bins|--set-bins|3|3 orientation bins.*orientation_bins [0-9]+ -> 3: test"
               "kittibox|--set-box|kitti|reported box 3.88 x 1.63 x 1.53 m.*-> 3.88 x 1.63 x 1.53: test"
               "box|--set-box|4,1.7,1.5|reported box 4.00 x 1.70 x 1.50 m"
               "refinement|--set-refinement|centre|refinement after NMS: centre.*refinement box_fit, size prior 3.88/0.41 x 1.63/0.13 x 1.53/0.13 m .* -> centre: test"
               "prior|--set-size-prior|5,0.2,2,0.1,1.8,0.1|refinement after NMS: box_fit, size prior 5.00/0.20 x 2.00/0.10 x 1.80/0.10 m"
               "heading|--set-heading|closeness|refinement after NMS: box_fit, heading closeness, size prior 3.88/0.41.*-> box_fit, heading closeness, size prior .*: test")
    string(REPLACE "|" ";" edit "${edit}")
    list(GET edit 0 what)
    list(GET edit 1 option)
    list(GET edit 2 value)
    list(GET edit 3 regex)
    vote3deep_add_app_test(NAME vote3deep_model_set_${what} EXPECT pass
      COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel ${option} ${value}
              -o ${CMAKE_CURRENT_BINARY_DIR}/car_${what}.v3dmodel --note test
      OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/car_${what}.v3dmodel)
    vote3deep_add_app_test(NAME vote3deep_model_show_${what} EXPECT pass
      COMMAND vote3deep_model ${CMAKE_CURRENT_BINARY_DIR}/car_${what}.v3dmodel
      REGEX "${regex}")
    set_tests_properties(vote3deep_model_show_${what} PROPERTIES
      DEPENDS vote3deep_model_set_${what})
  endforeach()
  vote3deep_add_app_test(NAME vote3deep_model_bad_bins EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-bins 0
            -o ${CMAKE_CURRENT_BINARY_DIR}/car_b0.v3dmodel
    REGEX "--set-bins")
  vote3deep_add_app_test(NAME vote3deep_model_bad_box EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-box 4,1.7
            -o ${CMAKE_CURRENT_BINARY_DIR}/car_badbox.v3dmodel
    REGEX "--set-box takes three")
  vote3deep_add_app_test(NAME vote3deep_model_bad_refinement EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-refinement fit
            -o ${CMAKE_CURRENT_BINARY_DIR}/car_badrefinement.v3dmodel
    REGEX "--set-refinement \"fit\" is not a refinement")
  vote3deep_add_app_test(NAME vote3deep_model_bad_size_prior EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-size-prior
            4,0.4,1.6,0,1.5,0.1 -o ${CMAKE_CURRENT_BINARY_DIR}/car_badprior.v3dmodel
    REGEX "--set-size-prior takes six positive sizes")
  vote3deep_add_app_test(NAME vote3deep_model_size_prior_without_box_fit EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/pedestrian.v3dmodel
            --set-size-prior kitti -o ${CMAKE_CURRENT_BINARY_DIR}/ped_badprior.v3dmodel
    REGEX "--set-size-prior is the box fit's")
  # The cyclist's heading back to its bin's, and refusals naming the option.
  vote3deep_add_app_test(NAME vote3deep_model_set_cyclist_heading EXPECT pass
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/cyclist.v3dmodel --set-heading bin
            -o ${CMAKE_CURRENT_BINARY_DIR}/cyclist_bin.v3dmodel
    OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/cyclist_bin.v3dmodel)
  vote3deep_add_app_test(NAME vote3deep_model_show_cyclist_heading EXPECT pass
    COMMAND vote3deep_model ${CMAKE_CURRENT_BINARY_DIR}/cyclist_bin.v3dmodel
    REGEX "refinement after NMS: centre, heading bin.*principal_axis -> centre, heading bin")
  set_tests_properties(vote3deep_model_show_cyclist_heading PROPERTIES
    DEPENDS vote3deep_model_set_cyclist_heading)
  vote3deep_add_app_test(NAME vote3deep_model_heading_contradicts EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/car.v3dmodel --set-heading
            principal_axis -o ${CMAKE_CURRENT_BINARY_DIR}/car_badheading.v3dmodel
    REGEX "--set-heading: heading principal_axis contradicts the method box_fit")
  vote3deep_add_app_test(NAME vote3deep_model_bad_heading EXPECT fail
    COMMAND vote3deep_model ${PROJECT_SOURCE_DIR}/data/models/cyclist.v3dmodel --set-heading pca
            -o ${CMAKE_CURRENT_BINARY_DIR}/cyclist_badheading.v3dmodel
    REGEX "--set-heading \"pca\" is not a heading method")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/not_a_model.v3dmodel "V3DMODEL but not really")
  vote3deep_add_app_test(NAME vote3deep_model_bad_file EXPECT fail
    COMMAND vote3deep_model ${CMAKE_CURRENT_BINARY_DIR}/not_a_model.v3dmodel
    REGEX "not_a_model.v3dmodel")
endif()
