# Forces between the stores of two modules (see README.md in this folder).
add_library(rockblast_coupling STATIC coupling_module.cpp)
target_include_directories(rockblast_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rockblast_coupling PUBLIC rockblast_engine TBB::tbb)
set_property(GLOBAL APPEND PROPERTY ROCKBLAST_MODULES rockblast_coupling)
