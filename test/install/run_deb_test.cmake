# Script run by ctest (deb_package): builds the Debian packages from the build tree (cpack, one
# per install component), checks each one's dependencies and contents, and installs each in turn
# into a scratch root of its own (dpkg-deb -x: no root rights, nothing installed on the machine)
# together with only the project's packages it depends on, then uses it there: the runtime
# libraries alone; the -dev package consumed by examples/detect_library with CMake and with
# pkg-config; an unpacked app; the Python module imported and run; the ROS node's libraries
# resolved.  Every tag lintian reports (when installed) must be explained in docs/install.md.
# BUILD_DIR: the build tree; SCRATCH: a scratch folder; SOURCE_DIR: the repository;
# CLOUD: a point cloud to detect in; VERSION, SOVERSION: the libraries' expected versions;
# LIBDIR: the library folder under the prefix (lib/x86_64-linux-gnu); PYTHON: the python3 the
# module is built for (empty: none); PYTHONDIR: its install folder under the prefix.
cmake_minimum_required(VERSION 3.16)
function(run)
  cmake_parse_arguments(R "" "WORKING_DIRECTORY;OUTPUT" "COMMAND" ${ARGN})
  if(NOT R_WORKING_DIRECTORY)
    set(R_WORKING_DIRECTORY ${SCRATCH})
  endif()
  execute_process(COMMAND ${R_COMMAND} WORKING_DIRECTORY ${R_WORKING_DIRECTORY}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${R_COMMAND}\n${out}\n${err}")
  endif()
  if(R_OUTPUT)
    set(${R_OUTPUT} "${out}" PARENT_SCOPE)
  endif()
endfunction()
function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: output does not match '${regex}':\n${text}")
  endif()
endfunction()
function(expect_no_match text regex what)
  if(text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: '${regex}' must not appear in:\n${text}")
  endif()
endfunction()

unset(ENV{VOTE3DEEP_MODEL_DIR})  # the programs must find the package's own models
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})

# ---- the packages, from the build tree --------------------------------------------------------
run(COMMAND ${CMAKE_CPACK_COMMAND} -G DEB -B ${SCRATCH}/package --config
            ${BUILD_DIR}/CPackConfig.cmake
    WORKING_DIRECTORY ${BUILD_DIR})
set(runtime libpcl-vote3deep${SOVERSION})
set(expected ${runtime} libpcl-vote3deep-dev pcl-vote3deep-tools)
if(EXISTS ${BUILD_DIR}/ros/package)
  list(APPEND expected pcl-vote3deep-ros)
endif()
if(PYTHON)
  list(APPEND expected python3-pcl-vote3deep)
endif()
file(GLOB debs ${SCRATCH}/package/*.deb)
list(LENGTH debs n)
list(LENGTH expected n_expected)
if(NOT n EQUAL n_expected)
  message(FATAL_ERROR "expected ${n_expected} packages (${expected}), found ${n}: ${debs}")
endif()
set(all_files "")
foreach(pkg IN LISTS expected)
  file(GLOB deb ${SCRATCH}/package/${pkg}_${VERSION}_*.deb)
  if(NOT deb)
    message(FATAL_ERROR "no ${pkg}_${VERSION}_*.deb in ${SCRATCH}/package")
  endif()
  set(deb_${pkg} ${deb})
  run(COMMAND dpkg-deb --field ${deb} Depends OUTPUT depends)
  set(depends_${pkg} "${depends}")
  message(STATUS "${pkg} depends on: ${depends}")
  # Only the -dev package depends on -dev packages; only the ROS node on ROS; only the tools
  # (distributed training) on MPI; every other package of the project at this exact version.
  if(NOT pkg STREQUAL "libpcl-vote3deep-dev")
    expect_no_match("${depends}" "-dev[ ,(]|-dev$" "${pkg}: Depends")
  endif()
  if(NOT pkg STREQUAL "pcl-vote3deep-ros")
    expect_no_match("${depends}" "roscpp|nodelet|rosconsole" "${pkg}: Depends")
  endif()
  if(NOT pkg STREQUAL "pcl-vote3deep-tools")
    expect_no_match("${depends}" "openmpi|libmpi" "${pkg}: Depends")
  endif()
  if(NOT pkg STREQUAL runtime)
    expect_match("${depends}" "${runtime} \\(= ${VERSION}\\)" "${pkg}: Depends")
  endif()
  # No file in two packages.
  run(COMMAND dpkg-deb --fsys-tarfile ${deb} OUTPUT ignored)
  execute_process(COMMAND dpkg-deb -c ${deb} OUTPUT_VARIABLE listing)
  string(REGEX MATCHALL "\\./usr/[^\n]*[^/]\n" entries "${listing}")
  foreach(e IN LISTS entries)
    string(REGEX REPLACE " -> .*" "" e "${e}")
    string(STRIP "${e}" e)
    if(e IN_LIST all_files)
      message(FATAL_ERROR "${e} is in two packages (${pkg} and another)")
    endif()
    list(APPEND all_files ${e})
  endforeach()
endforeach()

# A scratch root per package: the package and the project's packages it depends on.
function(unpack name)
  set(root ${SCRATCH}/root_${name})
  foreach(pkg IN LISTS ARGN)
    run(COMMAND dpkg-deb -x ${deb_${pkg}} ${root})
  endforeach()
endfunction()

# ---- runtime alone: versioned libraries with their SONAME links and the models, nothing else ---
unpack(runtime ${runtime})
set(usr ${SCRATCH}/root_runtime/usr)
file(GLOB libs ${usr}/${LIBDIR}/libpcl_vote3deep_*.so.${VERSION})
list(LENGTH libs n)
if(n LESS 1)
  message(FATAL_ERROR "no libpcl_vote3deep_*.so.${VERSION} under ${usr}/${LIBDIR}")
endif()
foreach(lib IN LISTS libs)
  string(REGEX REPLACE "\\.so\\.${VERSION}$" "" stem "${lib}")
  get_filename_component(name ${stem} NAME)
  if(NOT IS_SYMLINK ${stem}.so.${SOVERSION})
    message(FATAL_ERROR "${stem}.so.${SOVERSION}: missing (the SONAME link)")
  endif()
  if(EXISTS ${stem}.so)
    message(FATAL_ERROR "${stem}.so: the development link belongs in the -dev package")
  endif()
  run(COMMAND readelf -d ${lib} OUTPUT dynamic)
  expect_match("${dynamic}" "SONAME\\)[^\n]*\\[${name}\\.so\\.${SOVERSION}\\]" "readelf -d ${lib}")
endforeach()
foreach(f share/pcl_vote3deep/models/car.v3dmodel share/pcl_vote3deep/models/pedestrian.v3dmodel
          share/pcl_vote3deep/models/cyclist.v3dmodel)
  if(NOT EXISTS ${usr}/${f})
    message(FATAL_ERROR "${runtime} lacks usr/${f}")
  endif()
endforeach()
foreach(d include bin ${LIBDIR}/pkgconfig ${LIBDIR}/cmake)
  if(EXISTS ${usr}/${d})
    message(FATAL_ERROR "${runtime} holds usr/${d} (belongs in another package)")
  endif()
endforeach()

# ---- -dev (with runtime): the outside consumer with CMake and with pkg-config ------------------
unpack(dev ${runtime} libpcl-vote3deep-dev)
set(usr ${SCRATCH}/root_dev/usr)
foreach(f include/pcl_vote3deep/detection/vote3deep_detector.h
          include/pcl_vote3deep/engine/bundled_model_directory.h
          ${LIBDIR}/cmake/pcl_vote3deep/pcl_vote3deepConfig.cmake
          ${LIBDIR}/pkgconfig/pcl_vote3deep.pc ${LIBDIR}/libpcl_vote3deep.so)
  if(NOT EXISTS ${usr}/${f})
    message(FATAL_ERROR "libpcl-vote3deep-dev lacks usr/${f}")
  endif()
endforeach()
set(example ${SOURCE_DIR}/examples/detect_library)
run(COMMAND ${CMAKE_COMMAND} -S ${example} -B ${SCRATCH}/cmake_consumer
            -DCMAKE_PREFIX_PATH=${usr} -DCMAKE_BUILD_TYPE=Release OUTPUT configured)
expect_match("${configured}" "bundled models: ${usr}/share/pcl_vote3deep/models"
             "pcl_vote3deep_MODEL_DIR")
run(COMMAND ${CMAKE_COMMAND} --build ${SCRATCH}/cmake_consumer -j2)
run(COMMAND ${SCRATCH}/cmake_consumer/detect_library ${CLOUD} OUTPUT detected_cmake)
expect_match("${detected_cmake}" "^models ${usr}/share/pcl_vote3deep/models\n.*[1-9][0-9]* detections"
             "detect_library (CMake)")

# pkg-config: Libs is the umbrella alone; the same program, compiled and linked by its flags.
set(ENV{PKG_CONFIG_PATH} ${usr}/${LIBDIR}/pkgconfig)
run(COMMAND pkg-config --modversion pcl_vote3deep OUTPUT pc_version)
expect_match("${pc_version}" "^${VERSION}\n" "pkg-config --modversion")
run(COMMAND pkg-config --libs pcl_vote3deep OUTPUT pc_libs)
expect_match("${pc_libs}" "^-L[^ ]+ -lpcl_vote3deep( |$)" "pkg-config --libs")
expect_no_match("${pc_libs}" "pcl_vote3deep_|OpenNI|openni|vtk" "pkg-config --libs")
message(STATUS "pkg-config --libs pcl_vote3deep: ${pc_libs}")
run(COMMAND pkg-config --cflags --libs pcl_vote3deep OUTPUT pc_flags)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
run(COMMAND c++ -std=c++17 -O2 ${example}/main.cpp -o ${SCRATCH}/pkgconfig_consumer ${pc_flags})
set(ENV{LD_LIBRARY_PATH} ${usr}/${LIBDIR})
run(COMMAND ${SCRATCH}/pkgconfig_consumer ${CLOUD} OUTPUT detected_pc)
if(NOT detected_pc STREQUAL detected_cmake)
  message(FATAL_ERROR "pkg-config and CMake builds differ:\n${detected_pc}\n---\n${detected_cmake}")
endif()
unset(ENV{LD_LIBRARY_PATH})
unset(ENV{PKG_CONFIG_PATH})

# ---- tools (with runtime): an unpacked app finds its libraries (RUNPATH, the private training
# and simulation libraries included) and the unpacked models ------------------------------------
unpack(tools ${runtime} pcl-vote3deep-tools)
set(usr ${SCRATCH}/root_tools/usr)
run(COMMAND ${usr}/bin/vote3deep_detect ${CLOUD} --output ${SCRATCH}/detect_out OUTPUT ignored)
file(GLOB results ${SCRATCH}/detect_out/*.txt)
list(LENGTH results n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "the unpacked vote3deep_detect wrote ${n} result files")
endif()
foreach(app vote3deep_train vote3deep_simulate)
  run(COMMAND ldd ${usr}/bin/${app} OUTPUT linked)
  expect_no_match("${linked}" "not found" "ldd ${app}")
  expect_match("${linked}" "root_tools/usr/[a-z/.]*${LIBDIR}/pcl_vote3deep/libpcl_vote3deep_"
               "ldd ${app}")
  run(COMMAND ${usr}/bin/${app} --help OUTPUT ignored)
endforeach()
if(EXISTS ${usr}/include OR EXISTS ${usr}/${LIBDIR}/cmake)
  message(FATAL_ERROR "pcl-vote3deep-tools holds development files")
endif()

# ---- python (with runtime): import pcl_vote3deep from the unpacked tree and detect ----------------
if(PYTHON)
  unpack(python ${runtime} python3-pcl-vote3deep)
  set(usr ${SCRATCH}/root_python/usr)
  set(ENV{PYTHONPATH} ${usr}/${PYTHONDIR})
  file(WRITE ${SCRATCH}/import_test.py "import pcl_vote3deep as v\n"
       "b = v.Detector().detect(v.load_cloud('${CLOUD}'))\n"
       "print(v.__file__, v.bundled_model_directory(), len(b))\n")
  run(COMMAND ${PYTHON} ${SCRATCH}/import_test.py OUTPUT imported)
  expect_match("${imported}" "^${usr}/${PYTHONDIR}/pcl_vote3deep/__init__.py ${usr}/share/pcl_vote3deep/models [1-9]"
               "import pcl_vote3deep (unpacked)")
  unset(ENV{PYTHONPATH})
endif()

# ---- ros (with runtime): the node's libraries resolve ----------------------------------------------
if(EXISTS ${BUILD_DIR}/ros/package)
  unpack(ros ${runtime} pcl-vote3deep-ros)
  set(usr ${SCRATCH}/root_ros/usr)
  run(COMMAND ldd ${usr}/bin/vote3deep_ros_node OUTPUT linked)
  expect_no_match("${linked}" "not found" "ldd vote3deep_ros_node")
  foreach(f share/vote3deep_ros/package.xml share/vote3deep_ros/launch/vote3deep.launch)
    if(NOT EXISTS ${usr}/${f})
      message(FATAL_ERROR "pcl-vote3deep-ros lacks usr/${f}")
    endif()
  endforeach()
endif()

# ---- lintian: every tag it reports is explained in docs/install.md ------------------------------
find_program(LINTIAN lintian)
if(LINTIAN)
  file(READ ${SOURCE_DIR}/docs/install.md install_md)
  foreach(pkg IN LISTS expected)
    execute_process(COMMAND ${LINTIAN} --no-tag-display-limit ${deb_${pkg}}
                    OUTPUT_VARIABLE tags ERROR_VARIABLE lintian_err)
    string(REGEX MATCHALL "[EWIP]: [^ ]+: [a-z0-9.+-]+" found "${tags}")
    foreach(t IN LISTS found)
      string(REGEX REPLACE "^[EWIP]: [^ ]+: " "" tag "${t}")
      string(FIND "${install_md}" "`${tag}`" at)
      if(at EQUAL -1)
        message(FATAL_ERROR "lintian ${pkg}: tag ${tag} is not explained in docs/install.md:\n${tags}")
      endif()
    endforeach()
    message(STATUS "lintian ${pkg}:\n${tags}")
  endforeach()
endif()
message(STATUS "${expected}: dependencies, contents, each package unpacked with only its own, consumers OK")
