add_library(rockblast_engine STATIC case.cpp fields.cpp grid.cpp graph.cpp output.cpp simulation.cpp)
target_include_directories(rockblast_engine PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(rockblast_engine PUBLIC TBB::tbb Eigen3::Eigen spdlog::spdlog
  nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
