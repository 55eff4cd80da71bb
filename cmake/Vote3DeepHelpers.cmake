# Helpers shared by the module CMakeLists.

set(VOTE3DEEP_WARNINGS -Wall -Wextra)
set(VOTE3DEEP_MODULE_TARGETS "" CACHE INTERNAL "module libraries")

# vote3deep_add_module(NAME SOURCES... [DEPS targets...])
# Creates library pcl_vote3deep_NAME, exported as pcl_vote3deep::NAME; without SOURCES a
# header-only (INTERFACE) library whose PUBLIC_DEPS are its interface.
function(vote3deep_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(tgt pcl_vote3deep_${name})
  if(NOT M_SOURCES)
    add_library(${tgt} INTERFACE)
    add_library(pcl_vote3deep::${name} ALIAS ${tgt})
    set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${name})
    target_include_directories(${tgt} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${tgt} INTERFACE ${M_PUBLIC_DEPS})
    install(TARGETS ${tgt} EXPORT pcl_vote3deepTargets)
    set(VOTE3DEEP_MODULE_TARGETS ${VOTE3DEEP_MODULE_TARGETS} ${tgt} CACHE INTERNAL "module libraries")
    return()
  endif()
  add_library(${tgt} ${M_SOURCES})
  add_library(pcl_vote3deep::${name} ALIAS ${tgt})
  # Versioned SONAME: libpcl_vote3deep_NAME.so.MAJOR.MINOR (0.x releases break the ABI at
  # each minor version, as the package config's SameMinorVersion says).
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${name} VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${tgt} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${tgt} PRIVATE ${VOTE3DEEP_WARNINGS})
  target_link_libraries(${tgt} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  install(TARGETS ${tgt} EXPORT pcl_vote3deepTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(VOTE3DEEP_MODULE_TARGETS ${VOTE3DEEP_MODULE_TARGETS} ${tgt} CACHE INTERNAL "module libraries")
endfunction()

# vote3deep_add_app(NAME SOURCES... [LIBS targets...]) -- an installed command-line app.
function(vote3deep_add_app name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${VOTE3DEEP_WARNINGS})
  target_link_libraries(${name} PRIVATE ${A_LIBS} Boost::program_options)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# vote3deep_add_gtest(NAME SOURCES... [LIBS targets...]) -- a GoogleTest executable whose
# cases are discovered by ctest.  Tests run from test/ data paths given by VOTE3DEEP_DATA_DIR.
function(vote3deep_add_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${VOTE3DEEP_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    VOTE3DEEP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    VOTE3DEEP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # test/common/
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# vote3deep_add_app_test(NAME <test> EXPECT pass|fail COMMAND <app> <args...>
#                        [REGEX <regex>] [NOT_REGEX <regex>] [OUTPUT_FILE <path>])
# An app run as a test through RunAppTest.cmake: checks the exit status as well as the output.
function(vote3deep_add_app_test)
  cmake_parse_arguments(T "" "NAME;EXPECT;REGEX;NOT_REGEX;OUTPUT_FILE" "COMMAND" ${ARGN})
  set(cmd "")
  foreach(a IN LISTS T_COMMAND)
    if(TARGET ${a})
      list(APPEND cmd "$<TARGET_FILE:${a}>")
    else()
      list(APPEND cmd "${a}")
    endif()
  endforeach()
  string(REPLACE ";" "$<SEMICOLON>" cmd_joined "${cmd}")  # one argument for cmake -D
  set(args "-DCMD=${cmd_joined}" -DEXPECT=${T_EXPECT})
  if(DEFINED T_REGEX)
    list(APPEND args "-DREGEX=${T_REGEX}")
  endif()
  if(DEFINED T_NOT_REGEX)
    list(APPEND args "-DNOT_REGEX=${T_NOT_REGEX}")
  endif()
  if(DEFINED T_OUTPUT_FILE)
    list(APPEND args "-DOUTPUT_FILE=${T_OUTPUT_FILE}")
  endif()
  add_test(NAME ${T_NAME} COMMAND ${CMAKE_COMMAND} ${args} -P
                                  ${PROJECT_SOURCE_DIR}/cmake/RunAppTest.cmake)
endfunction()
