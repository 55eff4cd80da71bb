# Helpers shared by the module CMakeLists.

set(VOTE3DEEP_WARNINGS -Wall -Wextra)
set(VOTE3DEEP_MODULE_TARGETS "" CACHE INTERNAL "module libraries")
set(VOTE3DEEP_PRIVATE_MODULE_TARGETS "" CACHE INTERNAL "module libraries private to the apps")
# Private libraries' install folder (a subfolder of the library folder, as Debian keeps a
# package's private libraries): the apps find them by their RUNPATH, consumers never see them.
set(VOTE3DEEP_INSTALL_PRIVATE_LIBDIR ${CMAKE_INSTALL_LIBDIR}/pcl_vote3deep)

# vote3deep_add_module(NAME [PRIVATE] SOURCES... [PUBLIC_DEPS targets...] [PRIVATE_DEPS ...])
# Creates library pcl_vote3deep_NAME, exported as pcl_vote3deep::NAME (package component
# runtime; its development link in dev); without SOURCES a header-only (INTERFACE) library
# whose PUBLIC_DEPS are its interface (component dev).  PRIVATE: a library only the apps use (training):
# installed with the apps (component tools) into VOTE3DEEP_INSTALL_PRIVATE_LIBDIR, not
# exported, not in the umbrella target or pkg-config, its headers not installed
# (docs/architecture.md: public API).
function(vote3deep_add_module name)
  cmake_parse_arguments(M "PRIVATE" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(tgt pcl_vote3deep_${name})
  if(NOT M_SOURCES)
    add_library(${tgt} INTERFACE)
    add_library(pcl_vote3deep::${name} ALIAS ${tgt})
    set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${name})
    target_include_directories(${tgt} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${tgt} INTERFACE ${M_PUBLIC_DEPS})
    install(TARGETS ${tgt} EXPORT pcl_vote3deepTargets COMPONENT dev)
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
  if(M_PRIVATE)
    if(BUILD_SHARED_LIBS)
      # No development link, no SONAME package: a private library of the tools package.  It
      # finds the public modules one folder up and the other private ones (training links
      # simulation) beside itself.
      set_target_properties(${tgt} PROPERTIES INSTALL_RPATH "$ORIGIN/..;$ORIGIN")
      install(TARGETS ${tgt} LIBRARY DESTINATION ${VOTE3DEEP_INSTALL_PRIVATE_LIBDIR}
              COMPONENT tools NAMELINK_SKIP)
    endif()
    set(VOTE3DEEP_PRIVATE_MODULE_TARGETS ${VOTE3DEEP_PRIVATE_MODULE_TARGETS} ${tgt}
        CACHE INTERNAL "module libraries private to the apps")
    return()
  endif()
  # The installed library finds the modules it links beside itself (a RUNPATH serves only its
  # own object's dependencies, so each library needs its own).
  set_target_properties(${tgt} PROPERTIES INSTALL_RPATH "$ORIGIN")
  install(TARGETS ${tgt} EXPORT pcl_vote3deepTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  set(VOTE3DEEP_MODULE_TARGETS ${VOTE3DEEP_MODULE_TARGETS} ${tgt} CACHE INTERNAL "module libraries")
endfunction()

# vote3deep_add_app(NAME SOURCES... [LIBS targets...] [COMPONENT c]) -- an installed
# command-line app (package component tools unless given).
function(vote3deep_add_app name)
  cmake_parse_arguments(A "" "COMPONENT" "SOURCES;LIBS" ${ARGN})
  if(NOT A_COMPONENT)
    set(A_COMPONENT tools)
  endif()
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${VOTE3DEEP_WARNINGS})
  target_link_libraries(${name} PRIVATE ${A_LIBS} Boost::program_options)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${A_COMPONENT})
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
