# The apps' one command-line convention (docs/apps.md): -h everywhere, no arguments -> usage and
# exit 2, -o/--output and -t/--threads where an app has them, one --crop syntax, negative numbers
# as option values, the old spellings still working for one release with a deprecation warning,
# and vote3deep_detect's two output formats read back by vote3deep_bev.  (A REGEX sees stdout
# followed by stderr.)
set(data ${PROJECT_SOURCE_DIR}/data)
set(out ${CMAKE_CURRENT_BINARY_DIR}/apps)
file(MAKE_DIRECTORY ${out})
set(frame ${data}/kitti_sample/velodyne/000000.bin)

foreach(app vote3deep_bev vote3deep_demo vote3deep_detect vote3deep_eval vote3deep_features
            vote3deep_model vote3deep_plot vote3deep_realism vote3deep_simulate vote3deep_train)
  if(TARGET ${app})
    vote3deep_add_app_test(NAME ${app}_no_arguments EXPECT 2 COMMAND ${app}
      REGEX "usage error: no arguments given.*-h \\[ --help \\]")
    vote3deep_add_app_test(NAME ${app}_short_help EXPECT pass COMMAND ${app} -h
      REGEX "-h \\[ --help \\]")
  endif()
endforeach()
foreach(app vote3deep_bev vote3deep_demo vote3deep_detect vote3deep_features vote3deep_model
            vote3deep_plot vote3deep_simulate vote3deep_train)
  if(TARGET ${app})
    vote3deep_add_app_test(NAME ${app}_output_option EXPECT pass COMMAND ${app} --help
      REGEX "-o \\[ --output \\] arg")
  endif()
endforeach()
foreach(app vote3deep_demo vote3deep_detect vote3deep_simulate vote3deep_train)
  if(TARGET ${app})
    vote3deep_add_app_test(NAME ${app}_threads_option EXPECT pass COMMAND ${app} --help
      REGEX "-t \\[ --threads \\] arg")
  endif()
endforeach()

if(TARGET vote3deep_features)
  vote3deep_add_app_test(NAME vote3deep_features_convention EXPECT pass
    COMMAND vote3deep_features ${frame} -o ${out}/features_new.pcd --crop=0,-20,-3,40,20,1
            --yaw -0.5
    REGEX "points cropped: +[1-9]" NOT_REGEX "deprecated" OUTPUT_FILE ${out}/features_new.pcd)
  vote3deep_add_app_test(NAME vote3deep_features_old_spellings EXPECT pass
    COMMAND vote3deep_features ${frame} ${out}/features_old.pcd --crop 0 -20 -3 40 20 1
    REGEX "--crop with six separate numbers is deprecated, use --crop=0,-20,-3,40,20,1.*OUTPUT.pcd as a second argument is deprecated, use -o/--output"
    OUTPUT_FILE ${out}/features_old.pcd)
  vote3deep_add_app_test(NAME vote3deep_features_bad_crop EXPECT 2
    COMMAND vote3deep_features ${frame} -o ${out}/features_bad.pcd --crop=0,0,0,1,1
    REGEX "--crop '0,0,0,1,1' is not XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX")
endif()
if(TARGET vote3deep_bev)
  vote3deep_add_app_test(NAME vote3deep_bev_old_out EXPECT pass
    COMMAND vote3deep_bev --out ${out}/bev_old.png ${data}/kitti_sample:000000
    REGEX "--out is deprecated, use -o/--output" OUTPUT_FILE ${out}/bev_old.png)
  vote3deep_add_app_test(NAME vote3deep_bev_needs_output EXPECT 2
    COMMAND vote3deep_bev ${data}/kitti_sample:000000 REGEX "-o/--output OUT.png is required")
endif()
if(TARGET vote3deep_eval)
  vote3deep_add_app_test(NAME vote3deep_eval_old_spellings EXPECT fail
    COMMAND vote3deep_eval --gt ${out}/no_labels --results ${out}/no_results
    REGEX "--gt is deprecated, use --labels.*--results is deprecated, use RESULTS_DIR as an argument.*no_labels")
  vote3deep_add_app_test(NAME vote3deep_eval_needs_labels EXPECT 2
    COMMAND vote3deep_eval ${out}/no_results REGEX "--labels LABEL_DIR is required")
endif()
if(TARGET vote3deep_model)
  vote3deep_add_app_test(NAME vote3deep_model_old_file EXPECT pass
    COMMAND vote3deep_model --file ${data}/models/car.v3dmodel
    REGEX "class Car.*--file is deprecated, use FILE as an argument")
endif()
if(TARGET vote3deep_plot)
  file(WRITE ${out}/plot_spec.json "{\"series\": [{\"label\": \"a\", \"x\": [1, 2], \"y\": [1, 2]}]}")
  vote3deep_add_app_test(NAME vote3deep_plot_old_spellings EXPECT pass
    COMMAND vote3deep_plot --spec ${out}/plot_spec.json --out ${out}/plot_old.png
    REGEX "--spec is deprecated.*--out is deprecated" OUTPUT_FILE ${out}/plot_old.png)
endif()
if(TARGET vote3deep_simulate)
  vote3deep_add_app_test(NAME vote3deep_simulate_old_config_short EXPECT fail
    COMMAND vote3deep_simulate -c ${out}/no_config.json --print-config
    REGEX "-c is deprecated, use --config.*no_config.json")
endif()
if(TARGET vote3deep_train)
  vote3deep_add_app_test(NAME vote3deep_train_positional_data EXPECT fail
    COMMAND vote3deep_train ${out}/no_such_folder --val-data ${data}/kitti_sample
            -o ${out}/train_bad
    REGEX "no_such_folder: training data folder does not exist" NOT_REGEX "deprecated")
  vote3deep_add_app_test(NAME vote3deep_train_old_spellings EXPECT fail
    COMMAND vote3deep_train --data ${out}/no_such_folder --val-data ${data}/kitti_sample
            --out ${out}/train_bad
    REGEX "--data is deprecated.*--out is deprecated.*no_such_folder: training data folder")
endif()
if(TARGET vote3deep_demo)
  vote3deep_add_app_test(NAME vote3deep_demo_old_out EXPECT pass
    COMMAND vote3deep_demo ${frame} --out ${out}/demo_old -t 2
    REGEX "wrote .*demo_old_bev.png.*--out is deprecated, use -o/--output"
    OUTPUT_FILE ${out}/demo_old_bev.png)
endif()

# vote3deep_detect's two formats, drawn by vote3deep_bev: sensor-frame JSON as it is, KITTI
# lines written without --calib in KITTI's axes without a calibration.
if(TARGET vote3deep_detect AND TARGET vote3deep_bev)
  foreach(format json kitti)
    vote3deep_add_app_test(NAME vote3deep_detect_format_${format} EXPECT pass
      COMMAND vote3deep_detect ${frame} --format ${format} -o ${out}/detect_${format} --overwrite
              -t 2
      REGEX "1 detected")
    set_tests_properties(vote3deep_detect_format_${format} PROPERTIES
      FIXTURES_SETUP detect_${format})
  endforeach()
  vote3deep_add_app_test(NAME vote3deep_bev_draws_json_detections EXPECT pass
    COMMAND vote3deep_bev ${frame} --detections ${out}/detect_json/000000.json
            -o ${out}/bev_json.png
    REGEX "0 labels, [1-9][0-9]* boxes drawn" OUTPUT_FILE ${out}/bev_json.png)
  set_tests_properties(vote3deep_bev_draws_json_detections PROPERTIES
    FIXTURES_REQUIRED detect_json)
  vote3deep_add_app_test(NAME vote3deep_bev_draws_uncalibrated_kitti EXPECT pass
    COMMAND vote3deep_bev ${frame} --detections ${out}/detect_kitti/000000.txt
            -o ${out}/bev_kitti.png
    REGEX "0 labels, [1-9][0-9]* boxes drawn.*no calibration given"
    OUTPUT_FILE ${out}/bev_kitti.png)
  set_tests_properties(vote3deep_bev_draws_uncalibrated_kitti PROPERTIES
    FIXTURES_REQUIRED detect_kitti)
endif()
