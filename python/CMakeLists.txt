# The Python package pcl_vote3deep (pybind11 + numpy): the C++ module pcl_vote3deep._core and the
# pure-Python package around it (pcl_vote3deep/__init__.py).  Built into <build>/python/ so
# `PYTHONPATH=build/python python3 -c "import pcl_vote3deep"` works from the build; installed
# into VOTE3DEEP_INSTALL_PYTHONDIR (Debian's lib/python3/dist-packages) as the Debian package's
# python component.  Built for Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise
# (a pyenv python3 first on the PATH would otherwise be found).  Tests: python/tests (pytest from
# ctest).  docs/python.md.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python bindings: off (needs python3-dev and pybind11-dev)")
  return()
endif()
message(STATUS "Python bindings: for ${Python_EXECUTABLE} (${Python_VERSION})")
set(VOTE3DEEP_PYTHON_VERSION ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR} CACHE INTERNAL
    "the python3 the module is built for (the Debian package's dependency)")
set(VOTE3DEEP_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "that python3")

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/pcl_vote3deep)

# NO_EXTRAS: no LTO (its serial-compilation warning; the module only converts and calls), the
# packages strip (CPACK_STRIP_FILES).
pybind11_add_module(vote3deep_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(vote3deep_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_compile_options(vote3deep_python PRIVATE ${VOTE3DEEP_WARNINGS})
target_include_directories(vote3deep_python PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(vote3deep_python PRIVATE pcl_vote3deep_detection pcl_vote3deep_evaluation
                                               vote3deep_app_common)
# Installed: find the libraries from the package folder wherever the prefix is.
file(RELATIVE_PATH _rel ${CMAKE_INSTALL_PREFIX}/${VOTE3DEEP_INSTALL_PYTHONDIR}/pcl_vote3deep
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(vote3deep_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_rel}")

configure_file(pcl_vote3deep/__init__.py ${package_dir}/__init__.py COPYONLY)

install(TARGETS vote3deep_python LIBRARY DESTINATION ${VOTE3DEEP_INSTALL_PYTHONDIR}/pcl_vote3deep
        COMPONENT python)
install(FILES pcl_vote3deep/__init__.py DESTINATION ${VOTE3DEEP_INSTALL_PYTHONDIR}/pcl_vote3deep
        COMPONENT python)

if(VOTE3DEEP_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest)
    message(STATUS "Python tests: off (needs python3-pytest and python3-numpy)")
  else()
    add_test(NAME python_bindings
      COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
              PYTHONDONTWRITEBYTECODE=1 VOTE3DEEP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
              VOTE3DEEP_DETECT=$<TARGET_FILE:vote3deep_detect>
              VOTE3DEEP_EVAL=$<TARGET_FILE:vote3deep_eval>
              VOTE3DEEP_FEATURES=$<TARGET_FILE:vote3deep_features>
              VOTE3DEEP_TEST_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/test_scratch
              ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_bindings PROPERTIES TIMEOUT 600)
  endif()
endif()
