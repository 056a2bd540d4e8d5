# Explicit plane-strain finite elements (the copper liner, the drag cylinder).
#
# Until the engine (engine/, rockblast_engine, rockblast_all) is on this branch the folder also
# builds on its own: `cmake -S modules/fem -B build -G Ninja` configures the library, its tests
# (tests/*/fem_*.cpp, one executable per category) and its benchmark (bench/fem_*.cpp).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(rockblast_fem LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
  endif()
  set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
  add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  find_package(TBB REQUIRED)
  set(_fem_standalone ON)
  set(PROJECT_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  get_filename_component(PROJECT_SOURCE_DIR ${PROJECT_SOURCE_DIR} ABSOLUTE)
endif()

add_library(rockblast_fem STATIC
  mesh.cpp
  model.cpp
  verification.cpp
)
target_include_directories(rockblast_fem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rockblast_fem PUBLIC TBB::tbb)

if(_fem_standalone)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  include(GoogleTest)
  foreach(category unit physics determinism)
    file(GLOB _group CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${category}/fem_*.cpp)
    if(_group)
      add_executable(test_${category}_fem ${_group})
      target_link_libraries(test_${category}_fem PRIVATE rockblast_fem GTest::gtest_main)
      target_compile_definitions(test_${category}_fem PRIVATE
        ROCKBLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      gtest_discover_tests(test_${category}_fem DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${category})
    endif()
  endforeach()
  file(GLOB _bench CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/fem_*.cpp)
  if(_bench)
    add_executable(bench_fem ${_bench})
    target_link_libraries(bench_fem PRIVATE rockblast_fem benchmark::benchmark)
  endif()
else()
  set_property(GLOBAL APPEND PROPERTY ROCKBLAST_MODULES rockblast_fem)
endif()
