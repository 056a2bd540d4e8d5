# Gas dynamics with smoothed particles (see README.md in this folder).
add_library(rockblast_sph STATIC
  solver.cpp
  engine_shim.cpp
  initial_conditions.cpp
  diagnostics.cpp
  cases.cpp
  exact/riemann.cpp
  exact/sedov.cpp)
target_include_directories(rockblast_sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(rockblast_sph PUBLIC TBB::tbb)
if(TARGET rockblast_engine)
  target_link_libraries(rockblast_sph PUBLIC rockblast_engine)
endif()
set_property(GLOBAL APPEND PROPERTY ROCKBLAST_MODULES rockblast_sph)
