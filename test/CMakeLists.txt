# One subdirectory of tests per module.
foreach(module engine geometry io features detection kitti render evaluation simulation realism training install fuzz module_order)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt
     AND NOT module IN_LIST VOTE3DEEP_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
# The apps' one command-line convention, app by app.
include(${CMAKE_CURRENT_SOURCE_DIR}/app_conventions.cmake)
