cmake_minimum_required(VERSION 3.20)
project(fluidbed VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLUIDBED_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLUIDBED_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(FLUIDBED_NATIVE "Tune for the build machine's CPU (-march=native)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# The git commit goes into every output file's metadata, so a result can be traced to its code.
set(FLUIDBED_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/fluidbed/version.hpp)
add_custom_target(fluidbed_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT_FILE=${FLUIDBED_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${FLUIDBED_VERSION_HEADER}
  COMMENT "fluidbed version header")

set(FLUIDBED_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

file(GLOB_RECURSE FLUIDBED_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(fluidbed_core STATIC ${FLUIDBED_SOURCES})
add_dependencies(fluidbed_core fluidbed_version)
target_include_directories(fluidbed_core PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_include_directories(fluidbed_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(fluidbed_core PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES} OpenMP::OpenMP_CXX
  nlohmann_json::nlohmann_json)
target_compile_definitions(fluidbed_core PUBLIC ${HDF5_DEFINITIONS})
# The plot scripts are found in the source tree when fluidbed runs from its build folder.
target_compile_definitions(fluidbed_core PRIVATE FLUIDBED_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")
target_compile_options(fluidbed_core PRIVATE ${FLUIDBED_WARNINGS})
# Nothing reads errno after a square root or traps on floating-point exceptions (blow-ups are found
# by isfinite checks); honouring either keeps branches in the contact loop that stop it vectorising.
target_compile_options(fluidbed_core PUBLIC -fno-math-errno -fno-trapping-math)
if(FLUIDBED_NATIVE)
  target_compile_options(fluidbed_core PUBLIC -march=native)
endif()

add_executable(fluidbed apps/fluidbed.cpp)
target_link_libraries(fluidbed PRIVATE fluidbed_core CLI11::CLI11)
target_compile_options(fluidbed PRIVATE ${FLUIDBED_WARNINGS})
# Tests and scripts find the binary here without knowing the build folder.
set_target_properties(fluidbed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(FLUIDBED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(FLUIDBED_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
