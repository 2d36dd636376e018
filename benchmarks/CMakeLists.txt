# Google Benchmark kernels: every benchmarks/bench_*.cpp goes into one binary.
file(GLOB FLUIDBED_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(FLUIDBED_BENCH_SOURCES)
  add_executable(fluidbed_bench ${FLUIDBED_BENCH_SOURCES})
  target_link_libraries(fluidbed_bench PRIVATE fluidbed_tools benchmark::benchmark_main)
  set_target_properties(fluidbed_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
