# Runs one app as a ctest and checks its exit status and output (PASS_REGULAR_EXPRESSION alone
# would ignore the exit status).  Invoked as
#   cmake -DCMD=<;-list> -DEXPECT=fail|pass|<code> [-DREGEX=<regex>] [-DOUTPUT_FILE=<path>]
#         [-DNOT_REGEX=<regex>] -P RunAppTest.cmake
# EXPECT=fail: the command must exit non-zero and its output must match REGEX.
# EXPECT=<code> (a number, e.g. 2): the command must exit with exactly that status (the codes of
# apps/common/app_common.h: 1 error, 2 usage error, 3 batch with failed inputs).
# EXPECT=pass: the command must exit 0, its output must match REGEX (if given) and OUTPUT_FILE
# (if given) must exist and be non-empty afterwards.
if(NOT DEFINED CMD OR NOT DEFINED EXPECT)
  message(FATAL_ERROR "RunAppTest.cmake: CMD and EXPECT are required")
endif()
if(DEFINED OUTPUT_FILE)
  file(REMOVE "${OUTPUT_FILE}")
endif()
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 300)
set(all "${out}${err}")
message("${all}")
if(EXPECT MATCHES "^[0-9]+$")
  if(NOT rc STREQUAL "${EXPECT}")
    message(FATAL_ERROR "expected exit status ${EXPECT}, got '${rc}'")
  endif()
elseif(EXPECT STREQUAL "fail")
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit status, got 0")
  endif()
  if(NOT rc MATCHES "^[0-9]+$")
    message(FATAL_ERROR "expected a clean non-zero exit, got '${rc}' (crash or timeout?)")
  endif()
elseif(NOT rc EQUAL 0)
  message(FATAL_ERROR "expected exit status 0, got '${rc}'")
endif()
if(DEFINED REGEX AND NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}'")
endif()
if(DEFINED NOT_REGEX AND all MATCHES "${NOT_REGEX}")
  message(FATAL_ERROR "output matches '${NOT_REGEX}', which it must not")
endif()
if(DEFINED OUTPUT_FILE)
  if(NOT EXISTS "${OUTPUT_FILE}")
    message(FATAL_ERROR "expected output file ${OUTPUT_FILE} was not written")
  endif()
  file(SIZE "${OUTPUT_FILE}" size)
  if(size EQUAL 0)
    message(FATAL_ERROR "output file ${OUTPUT_FILE} is empty")
  endif()
endif()
