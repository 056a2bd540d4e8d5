add_executable(rockblast main.cpp)
target_link_libraries(rockblast PRIVATE rockblast_all CLI11::CLI11)
