# Gas dynamics with smoothed particles (see README.md in this folder).
add_library(rockblast_sph STATIC
  solver.cpp
  initial_conditions.cpp
  diagnostics.cpp
  cases.cpp
  sph_module.cpp
  exact/riemann.cpp
  exact/sedov.cpp
  exact/shear_layer.cpp
  exact/euler1d.cpp)
target_include_directories(rockblast_sph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rockblast_sph PUBLIC rockblast_engine TBB::tbb)
set_property(GLOBAL APPEND PROPERTY ROCKBLAST_MODULES rockblast_sph)
# GCC's straight-line vectoriser turns complex products into fused multiply-adds (vfmaddsub)
# wherever FMA is available, even under -ffp-contract=off, so the shear layer's eigenmode (complex
# arithmetic throughout) would differ in its last bits between the AVX-512 and the AVX2 / OFF
# builds. Without that pass every build gives the same bits.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(exact/shear_layer.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
