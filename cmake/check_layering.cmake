# ctest LayerRules: builds each layering probe of tests/layering on its own and checks that the
# upward ones fail for the include they make, and that the control builds.
# -DBUILD_DIR=... -DFAILING="target|regex;..." -DPASSING="target;..."
foreach(entry IN LISTS FAILING)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 target)
  list(GET parts 1 expected)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${target}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${target}: an upward include compiled")
  endif()
  if(NOT out MATCHES "${expected}")
    message(FATAL_ERROR "${target}: failed, but not with \"${expected}\":\n${out}")
  endif()
  message(STATUS "${target}: fails as it should (${expected})")
endforeach()
foreach(target IN LISTS PASSING)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${target}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${target}: a downward include did not compile:\n${out}")
  endif()
  message(STATUS "${target}: compiles")
endforeach()
