# Script run by ctest (deb_package): builds the Debian package from the build tree (cpack),
# unpacks it with dpkg-deb -x into a scratch root (no root rights, nothing installed), checks its
# contents, builds examples/detect_library against the unpacked tree with CMake and with
# pkg-config, runs both (they must find the unpacked models) and an unpacked app.
# BUILD_DIR: the build tree; SCRATCH: a scratch folder; SOURCE_DIR: the repository;
# CLOUD: a point cloud to detect in; VERSION, SOVERSION: the libraries' expected versions.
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

unset(ENV{VOTE3DEEP_MODEL_DIR})  # the programs must find the package's own models
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})

# The package, from the build tree.
run(COMMAND ${CMAKE_CPACK_COMMAND} -G DEB -B ${SCRATCH}/package --config
            ${BUILD_DIR}/CPackConfig.cmake
    WORKING_DIRECTORY ${BUILD_DIR})
file(GLOB debs ${SCRATCH}/package/*.deb)
list(LENGTH debs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one .deb in ${SCRATCH}/package, found ${n}: ${debs}")
endif()
run(COMMAND dpkg-deb --field ${debs} Package Version Depends OUTPUT fields)
expect_match("${fields}" "Package: pcl-vote3deep\nVersion: ${VERSION}\nDepends: .*libpcl-dev"
             "dpkg-deb --field")
set(root ${SCRATCH}/root)
run(COMMAND dpkg-deb -x ${debs} ${root})

# Contents: versioned libraries with their SONAME links, headers, CMake and pkg-config files,
# apps, models.
set(usr ${root}/usr)
file(GLOB libs ${usr}/lib/libpcl_vote3deep_*.so.${VERSION})
list(LENGTH libs n)
if(n LESS 1)
  message(FATAL_ERROR "no libpcl_vote3deep_*.so.${VERSION} under ${usr}/lib")
endif()
foreach(lib IN LISTS libs)
  string(REGEX REPLACE "\\.so\\.${VERSION}$" "" stem "${lib}")
  get_filename_component(name ${stem} NAME)
  foreach(link ${stem}.so ${stem}.so.${SOVERSION})
    if(NOT IS_SYMLINK ${link})
      message(FATAL_ERROR "${link}: missing (the development / SONAME link)")
    endif()
  endforeach()
  run(COMMAND readelf -d ${lib} OUTPUT dynamic)
  expect_match("${dynamic}" "SONAME\\)[^\n]*\\[${name}\\.so\\.${SOVERSION}\\]" "readelf -d ${lib}")
endforeach()
foreach(f include/pcl_vote3deep/detection/vote3deep_detector.h
          include/pcl_vote3deep/engine/bundled_model_directory.h
          lib/cmake/pcl_vote3deep/pcl_vote3deepConfig.cmake lib/pkgconfig/pcl_vote3deep.pc
          bin/vote3deep_detect share/pcl_vote3deep/models/car.v3dmodel
          share/pcl_vote3deep/models/pedestrian.v3dmodel
          share/pcl_vote3deep/models/cyclist.v3dmodel)
  if(NOT EXISTS ${usr}/${f})
    message(FATAL_ERROR "the package lacks usr/${f}")
  endif()
endforeach()

# CMake consumer.
set(example ${SOURCE_DIR}/examples/detect_library)
run(COMMAND ${CMAKE_COMMAND} -S ${example} -B ${SCRATCH}/cmake_consumer
            -DCMAKE_PREFIX_PATH=${usr} -DCMAKE_BUILD_TYPE=Release OUTPUT configured)
expect_match("${configured}" "bundled models: ${usr}/share/pcl_vote3deep/models"
             "pcl_vote3deep_MODEL_DIR")
run(COMMAND ${CMAKE_COMMAND} --build ${SCRATCH}/cmake_consumer -j2)
run(COMMAND ${SCRATCH}/cmake_consumer/detect_library ${CLOUD} OUTPUT detected_cmake)
expect_match("${detected_cmake}" "^models ${usr}/share/pcl_vote3deep/models\n.*[1-9][0-9]* detections"
             "detect_library (CMake)")

# pkg-config consumer: the same program, compiled and linked by pkg-config's flags alone.
set(ENV{PKG_CONFIG_PATH} ${usr}/lib/pkgconfig)
run(COMMAND pkg-config --modversion pcl_vote3deep OUTPUT pc_version)
expect_match("${pc_version}" "^${VERSION}\n" "pkg-config --modversion")
run(COMMAND pkg-config --cflags --libs pcl_vote3deep OUTPUT pc_flags)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
run(COMMAND c++ -std=c++17 -O2 ${example}/main.cpp -o ${SCRATCH}/pkgconfig_consumer ${pc_flags})
set(ENV{LD_LIBRARY_PATH} ${usr}/lib)
run(COMMAND ${SCRATCH}/pkgconfig_consumer ${CLOUD} OUTPUT detected_pc)
if(NOT detected_pc STREQUAL detected_cmake)
  message(FATAL_ERROR "pkg-config and CMake builds differ:\n${detected_pc}\n---\n${detected_cmake}")
endif()
unset(ENV{LD_LIBRARY_PATH})

# An unpacked app finds its libraries (RUNPATH) and the unpacked models.
run(COMMAND ${usr}/bin/vote3deep_detect ${CLOUD} --output ${SCRATCH}/detect_out OUTPUT ignored)
file(GLOB results ${SCRATCH}/detect_out/*.txt)
list(LENGTH results n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "the unpacked vote3deep_detect wrote ${n} result files")
endif()
message(STATUS "${debs}: contents, CMake and pkg-config consumers and the unpacked app OK")
