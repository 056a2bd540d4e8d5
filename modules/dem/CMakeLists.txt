add_library(rockblast_dem STATIC dem_module.cpp dem_output.cpp packing.cpp walls.cpp lab_test.cpp)
target_include_directories(rockblast_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rockblast_dem PUBLIC rockblast_engine)
set_property(GLOBAL APPEND PROPERTY ROCKBLAST_MODULES rockblast_dem)
