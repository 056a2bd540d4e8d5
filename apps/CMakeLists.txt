# Drivers: programs of several runs built on the engine and the registry (the calibration lab),
# above the modules; then the thin command line.
add_library(rockblast_drivers STATIC drivers/calibrate.cpp)
target_include_directories(rockblast_drivers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rockblast_drivers PUBLIC rockblast_all)
add_executable(rockblast main.cpp)
target_link_libraries(rockblast PRIVATE rockblast_drivers CLI11::CLI11)
