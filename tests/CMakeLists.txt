# Test layout: tests/<category>/<prefix>_<topic>.cpp, category in {unit, physics, determinism,
# input, output}. All files of one category sharing a prefix (engine, dem, sph, fem, ...) form one
# GoogleTest executable test_<category>_<prefix>; every TEST is its own ctest entry so
# `ctest -j2` spreads them over both cores.
include(GoogleTest)
set(ROCKBLAST_SOURCE_DIR ${PROJECT_SOURCE_DIR})
foreach(category unit physics determinism input output)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${category}/*.cpp)
  set(_prefixes "")
  foreach(_src ${_srcs})
    get_filename_component(_name ${_src} NAME_WE)
    string(REGEX REPLACE "_.*" "" _prefix ${_name})
    list(APPEND _prefixes ${_prefix})
  endforeach()
  list(REMOVE_DUPLICATES _prefixes)
  foreach(_prefix ${_prefixes})
    file(GLOB _group CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${category}/${_prefix}_*.cpp)
    set(_exe test_${category}_${_prefix})
    add_executable(${_exe} ${_group})
    target_link_libraries(${_exe} PRIVATE rockblast_drivers GTest::gtest_main)
    target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${_exe} PRIVATE
      ROCKBLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ROCKBLAST_BINARY="$<TARGET_FILE:rockblast>")
    add_dependencies(${_exe} rockblast)
    gtest_discover_tests(${_exe} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${category})
  endforeach()
endforeach()
