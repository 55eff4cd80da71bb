# One subdirectory of tests per module.
foreach(module engine io features render evaluation simulation detection training install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
