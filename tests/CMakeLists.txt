# One GoogleTest binary; every tests/test_*.cpp is part of it, each TEST a ctest case.
file(GLOB FLUIDBED_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(fluidbed_tests ${FLUIDBED_TEST_SOURCES})
target_link_libraries(fluidbed_tests PRIVATE fluidbed_core GTest::gtest_main)
target_compile_definitions(fluidbed_tests PRIVATE
  FLUIDBED_BINARY="$<TARGET_FILE:fluidbed>"
  FLUIDBED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(fluidbed_tests fluidbed)
include(GoogleTest)
# ctest runs tests side by side (-j); more OpenMP threads than cores would make every barrier
# wait for a descheduled thread, so each test process gets one.
gtest_discover_tests(fluidbed_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1")
