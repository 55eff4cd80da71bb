# One subdirectory of tests per module.
foreach(module engine geometry io features detection kitti render evaluation simulation realism training install fuzz apps module_order)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt
     AND NOT module IN_LIST VOTE3DEEP_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
