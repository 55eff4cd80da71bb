# The ROS 1 node and nodelet (vote3deep_ros): built when Debian's ROS 1 development packages
# are found (scripts/setup.sh installs them), skipped with a note otherwise.  Only this folder
# uses ROS; the library stays free of it.
#
# Messages are generated with gencpp directly (catkin's macros expect a catkin workspace).

set(_ros_missing "")
foreach(pkg roscpp roscpp_serialization rosconsole rostime std_msgs geometry_msgs sensor_msgs
            visualization_msgs pcl_conversions)
  find_package(${pkg} QUIET CONFIG)
  if(NOT ${pkg}_FOUND)
    list(APPEND _ros_missing ${pkg})
  endif()
endforeach()
# gencpp's script and template by hand: its CMake config pulls in catkin's workspace machinery.
find_file(VOTE3DEEP_ROS_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_path(VOTE3DEEP_ROS_GENCPP_TEMPLATES msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
find_path(VOTE3DEEP_ROS_STD_MSGS_DIR Header.msg PATHS /usr/share/std_msgs/msg NO_DEFAULT_PATH)
find_path(VOTE3DEEP_ROS_GEOMETRY_MSGS_DIR Point.msg PATHS /usr/share/geometry_msgs/msg
          NO_DEFAULT_PATH)
# dynamic_reconfigure's generator (a Python module) and its templates, run on cfg/Vote3Deep.cfg.
# Its headers and library by hand: its CMake config wants catkin's.
find_path(VOTE3DEEP_ROS_DYNCONF_DIR templates/ConfigType.h.template
          PATHS /usr/share/dynamic_reconfigure NO_DEFAULT_PATH)
find_path(VOTE3DEEP_ROS_DYNCONF_INCLUDE dynamic_reconfigure/server.h)
find_library(VOTE3DEEP_ROS_DYNCONF_LIBRARY dynamic_reconfigure_config_init_mutex)
# diagnostic_updater and tf2_ros (the optional ~target_frame) by hand too: tf2's CMake config
# pulls in message_generation, which wants catkin.  Their headers are in /usr/include.
find_path(VOTE3DEEP_ROS_DIAGNOSTIC_INCLUDE diagnostic_updater/diagnostic_updater.h)
find_path(VOTE3DEEP_ROS_TF2_INCLUDE tf2_ros/transform_listener.h)
find_library(VOTE3DEEP_ROS_DIAGNOSTIC_LIBRARY diagnostic_updater)
find_library(VOTE3DEEP_ROS_TF2_ROS_LIBRARY tf2_ros)
find_library(VOTE3DEEP_ROS_TF2_LIBRARY tf2)
# nodelet and pluginlib by hand: Debian's pluginlib is an ament package, whose CMake config wants
# ament's Python modules.
find_path(VOTE3DEEP_ROS_NODELET_INCLUDE nodelet/nodelet.h)
find_library(VOTE3DEEP_ROS_NODELET_LIBRARY nodeletlib)
find_library(VOTE3DEEP_ROS_CLASS_LOADER_LIBRARY class_loader)
# pluginlib's export macro and what it includes, each in /usr/include/<name>/<name>/.
set(VOTE3DEEP_ROS_PLUGIN_INCLUDES "")
foreach(header pluginlib/class_list_macros.hpp class_loader/class_loader.hpp
               rcpputils/shared_library.hpp rcutils/types.h)
  get_filename_component(pkg ${header} DIRECTORY)
  find_path(VOTE3DEEP_ROS_${pkg}_INCLUDE ${header} PATHS /usr/include/${pkg} NO_DEFAULT_PATH)
  if(NOT VOTE3DEEP_ROS_${pkg}_INCLUDE)
    list(APPEND _ros_missing ${pkg})
  endif()
  list(APPEND VOTE3DEEP_ROS_PLUGIN_INCLUDES ${VOTE3DEEP_ROS_${pkg}_INCLUDE})
endforeach()
foreach(v VOTE3DEEP_ROS_DYNCONF_DIR VOTE3DEEP_ROS_DYNCONF_INCLUDE VOTE3DEEP_ROS_DYNCONF_LIBRARY
          VOTE3DEEP_ROS_DIAGNOSTIC_INCLUDE VOTE3DEEP_ROS_TF2_INCLUDE VOTE3DEEP_ROS_DIAGNOSTIC_LIBRARY
          VOTE3DEEP_ROS_TF2_ROS_LIBRARY VOTE3DEEP_ROS_TF2_LIBRARY
          VOTE3DEEP_ROS_GENCPP VOTE3DEEP_ROS_GENCPP_TEMPLATES VOTE3DEEP_ROS_STD_MSGS_DIR
          VOTE3DEEP_ROS_GEOMETRY_MSGS_DIR VOTE3DEEP_ROS_NODELET_INCLUDE VOTE3DEEP_ROS_NODELET_LIBRARY VOTE3DEEP_ROS_CLASS_LOADER_LIBRARY)
  if(NOT ${v})
    list(APPEND _ros_missing ${v})
  endif()
endforeach()
# The Python that has genmsg/gencpp (Debian's; a pyenv or venv python on PATH may lack them).
if(NOT VOTE3DEEP_ROS_PYTHON)
  foreach(py /usr/bin/python3 python3)
    execute_process(COMMAND ${py} -c "import genmsg, gencpp, dynamic_reconfigure.parameter_generator_catkin" RESULT_VARIABLE _rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(VOTE3DEEP_ROS_PYTHON ${py} CACHE FILEPATH "Python with genmsg and gencpp")
      break()
    endif()
  endforeach()
endif()
if(NOT VOTE3DEEP_ROS_PYTHON)
  list(APPEND _ros_missing "python3 genmsg/gencpp/dynamic_reconfigure")
endif()
if(_ros_missing)
  message(STATUS "ROS 1 node not built (missing: ${_ros_missing}; scripts/setup.sh installs them)")
  return()
endif()
message(STATUS "ROS 1 node: vote3deep_ros_node and the vote3deep_ros/Vote3DeepNodelet")

# ---- messages -------------------------------------------------------------------------------
set(_msg_dir ${CMAKE_CURRENT_SOURCE_DIR}/msg)
set(_gen_include ${CMAKE_CURRENT_BINARY_DIR}/include)
set(_gen_headers "")
foreach(msg Detection DetectionArray)
  set(_out ${_gen_include}/vote3deep_ros/${msg}.h)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND ${VOTE3DEEP_ROS_PYTHON} ${VOTE3DEEP_ROS_GENCPP} ${_msg_dir}/${msg}.msg
            -Ivote3deep_ros:${_msg_dir} -Istd_msgs:${VOTE3DEEP_ROS_STD_MSGS_DIR}
            -Igeometry_msgs:${VOTE3DEEP_ROS_GEOMETRY_MSGS_DIR} -p vote3deep_ros
            -o ${_gen_include}/vote3deep_ros -e ${VOTE3DEEP_ROS_GENCPP_TEMPLATES}
    DEPENDS ${_msg_dir}/${msg}.msg ${_msg_dir}/Detection.msg
    COMMENT "Generating vote3deep_ros/${msg}.h")
  list(APPEND _gen_headers ${_out})
endforeach()
# The dynamic_reconfigure header (vote3deep_ros/Vote3DeepConfig.h).
set(_cfg_header ${_gen_include}/vote3deep_ros/Vote3DeepConfig.h)
add_custom_command(
  OUTPUT ${_cfg_header}
  COMMAND ${VOTE3DEEP_ROS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cfg/Vote3Deep.cfg
          ${VOTE3DEEP_ROS_DYNCONF_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cfg
          ${_gen_include}/vote3deep_ros ${CMAKE_CURRENT_BINARY_DIR}/cfg/python
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cfg/Vote3Deep.cfg
  COMMENT "Generating vote3deep_ros/Vote3DeepConfig.h")
list(APPEND _gen_headers ${_cfg_header})
add_custom_target(vote3deep_ros_messages DEPENDS ${_gen_headers})

set(_ros_includes ${roscpp_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS}
    ${visualization_msgs_INCLUDE_DIRS} ${geometry_msgs_INCLUDE_DIRS} ${std_msgs_INCLUDE_DIRS}
    ${pcl_conversions_INCLUDE_DIRS} ${VOTE3DEEP_ROS_DIAGNOSTIC_INCLUDE}
    ${VOTE3DEEP_ROS_DYNCONF_INCLUDE} ${VOTE3DEEP_ROS_TF2_INCLUDE})
set(_ros_libraries ${roscpp_LIBRARIES} ${rosconsole_LIBRARIES} ${roscpp_serialization_LIBRARIES}
    ${rostime_LIBRARIES} ${VOTE3DEEP_ROS_DIAGNOSTIC_LIBRARY} ${VOTE3DEEP_ROS_DYNCONF_LIBRARY}
    ${VOTE3DEEP_ROS_TF2_ROS_LIBRARY} ${VOTE3DEEP_ROS_TF2_LIBRARY})

# ---- the node's code (one library: node and nodelet share it) --------------------------------
add_library(vote3deep_ros STATIC src/point_cloud2_conversion.cpp src/detection_messages.cpp
                                 src/detector_node.cpp)
add_dependencies(vote3deep_ros vote3deep_ros_messages)
target_compile_options(vote3deep_ros PRIVATE ${VOTE3DEEP_WARNINGS})
target_include_directories(vote3deep_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${_gen_include}
                           ${PROJECT_SOURCE_DIR}/apps)
target_include_directories(vote3deep_ros SYSTEM PUBLIC ${_ros_includes})
target_link_libraries(vote3deep_ros PUBLIC pcl_vote3deep vote3deep_app_common ${_ros_libraries})

# A catkin-style package folder in the build tree, as roslaunch and pluginlib look for it:
# package/vote3deep_ros/ (package.xml, the plugin description, launch/) found through
# ROS_PACKAGE_PATH, and package/lib/ (the nodelet library; the node in lib/vote3deep_ros/) found
# through CMAKE_PREFIX_PATH; the test sets both.  Installed: <prefix>/share/vote3deep_ros,
# <prefix>/lib and <prefix>/bin, with links to the apps in <prefix>/lib/vote3deep_ros/ for rosrun.
set(VOTE3DEEP_ROS_PACKAGE_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/package)
set(_package_dir ${VOTE3DEEP_ROS_PACKAGE_PREFIX}/vote3deep_ros)
file(WRITE ${VOTE3DEEP_ROS_PACKAGE_PREFIX}/.catkin "")
foreach(f package.xml nodelet_plugins.xml launch/vote3deep.launch launch/vote3deep_rviz.launch
          rviz/vote3deep.rviz cfg/Vote3Deep.cfg)
  configure_file(${f} ${_package_dir}/${f} COPYONLY)
endforeach()
# The environment script the README names: `source build/ros/setup.bash` puts the package on
# ROS's package path (roslaunch, rosrun, pluginlib), keeping what was there (default /usr/share,
# where Debian's ROS packages live).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/setup.bash
"# Written by CMake (ros/CMakeLists.txt): the vote3deep_ros package of this build on ROS's paths.
export ROS_PACKAGE_PATH=${_package_dir}:\${ROS_PACKAGE_PATH:-/usr/share}
export CMAKE_PREFIX_PATH=${VOTE3DEEP_ROS_PACKAGE_PREFIX}\${CMAKE_PREFIX_PATH:+:\$CMAKE_PREFIX_PATH}
")

# The node, and vote3deep_ros_play (cloud files published as PointCloud2).
foreach(app vote3deep_ros_node vote3deep_ros_play)
  vote3deep_add_app(${app} SOURCES src/${app}.cpp LIBS vote3deep_ros COMPONENT ros)
  target_include_directories(${app} PRIVATE ${PROJECT_SOURCE_DIR}/apps)
  set_target_properties(${app} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${VOTE3DEEP_ROS_PACKAGE_PREFIX}/lib/vote3deep_ros)
endforeach()

# The nodelet plugin.
add_library(vote3deep_ros_nodelet SHARED src/vote3deep_nodelet.cpp)
target_compile_options(vote3deep_ros_nodelet PRIVATE ${VOTE3DEEP_WARNINGS})
target_include_directories(vote3deep_ros_nodelet SYSTEM PRIVATE ${VOTE3DEEP_ROS_NODELET_INCLUDE}
                           ${VOTE3DEEP_ROS_PLUGIN_INCLUDES})
target_link_libraries(vote3deep_ros_nodelet PRIVATE vote3deep_ros ${VOTE3DEEP_ROS_NODELET_LIBRARY}
                      ${VOTE3DEEP_ROS_CLASS_LOADER_LIBRARY})
set_target_properties(vote3deep_ros_nodelet PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${VOTE3DEEP_ROS_PACKAGE_PREFIX}/lib
  INSTALL_RPATH "$ORIGIN")  # installed beside the pcl_vote3deep libraries

install(TARGETS vote3deep_ros_nodelet LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ros)
install(FILES package.xml nodelet_plugins.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/vote3deep_ros
        COMPONENT ros)
install(DIRECTORY launch msg rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/vote3deep_ros COMPONENT ros)
install(FILES ${_gen_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vote3deep_ros COMPONENT ros)
file(RELATIVE_PATH _libexec_to_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/vote3deep_ros
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR})
install(CODE "
  set(_dir \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/vote3deep_ros\")
  file(MAKE_DIRECTORY \"\${_dir}\")
  foreach(app vote3deep_ros_node vote3deep_ros_play)
    file(CREATE_LINK ${_libexec_to_bin}/\${app} \"\${_dir}/\${app}\" SYMBOLIC)
  endforeach()" COMPONENT ros)

if(VOTE3DEEP_BUILD_TESTS)
  add_subdirectory(test)
endif()
