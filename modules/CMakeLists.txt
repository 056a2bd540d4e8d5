# The registry (one line per module in registry.cpp) and the umbrella target every app,
# test and benchmark links: the engine plus all modules.
get_property(_mods GLOBAL PROPERTY ROCKBLAST_MODULES)
add_library(rockblast_registry STATIC registry.cpp)
target_link_libraries(rockblast_registry PUBLIC rockblast_engine ${_mods})
add_library(rockblast_all INTERFACE)
target_link_libraries(rockblast_all INTERFACE rockblast_registry)
