# Explicit plane-strain finite elements (the copper liner, the drag cylinder).
add_library(rockblast_fem STATIC
  fem_module.cpp
  mesh.cpp
  model.cpp
  verification.cpp
)
target_include_directories(rockblast_fem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rockblast_fem PUBLIC rockblast_engine)
set_property(GLOBAL APPEND PROPERTY ROCKBLAST_MODULES rockblast_fem)
