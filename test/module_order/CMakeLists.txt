# The module order of docs/architecture.md, checked against what the targets really link: each
# module library's LINK_LIBRARIES (public and private; the private libraries too) written at generate time, read by
# check_module_order.cmake.  module_order_rejects_backward_arrow feeds the same script an arrow
# against the order (geometry linking evaluation) and a module missing from it, and passes only
# on the failure naming both.
set(links "")
foreach(tgt IN LISTS VOTE3DEEP_MODULE_TARGETS VOTE3DEEP_PRIVATE_MODULE_TARGETS)
  get_target_property(type ${tgt} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(prop INTERFACE_LINK_LIBRARIES)
  else()
    set(prop LINK_LIBRARIES)
  endif()
  string(APPEND links "${tgt}: $<JOIN:$<TARGET_PROPERTY:${tgt},${prop}>, >\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/module_links.txt CONTENT "${links}")
set(script ${CMAKE_CURRENT_SOURCE_DIR}/check_module_order.cmake)
set(doc ${PROJECT_SOURCE_DIR}/docs/architecture.md)
add_test(NAME module_order
  COMMAND ${CMAKE_COMMAND} -DLINKS=${CMAKE_CURRENT_BINARY_DIR}/module_links.txt -DDOC=${doc}
          -DTOP=${PROJECT_SOURCE_DIR}/CMakeLists.txt -P ${script})
set_tests_properties(module_order PROPERTIES
  PASS_REGULAR_EXPRESSION "module_order: [0-9]+ modules, [1-9][0-9]* links between them")

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/backward_links.txt
  "pcl_vote3deep_geometry: Eigen3::Eigen pcl_vote3deep_evaluation\n"
  "pcl_vote3deep_engine: pcl_vote3deep_geometry\n"
  "pcl_vote3deep_elsewhere: pcl_vote3deep::engine\n")
add_test(NAME module_order_rejects_backward_arrow
  COMMAND ${CMAKE_COMMAND} -DLINKS=${CMAKE_CURRENT_BINARY_DIR}/backward_links.txt -DDOC=${doc}
          -P ${script})
set_tests_properties(module_order_rejects_backward_arrow PROPERTIES
  PASS_REGULAR_EXPRESSION "module_order: geometry links evaluation, which comes after it.*module_order: elsewhere is a module library but not in the order"
  FAIL_REGULAR_EXPRESSION "all along")
