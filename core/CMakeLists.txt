# The core: particle storage, neighbour search, scene loading, the right-hand side,
# the time loop and output. Plugins fill its slots.
add_library(sph_core STATIC
  config/yaml_schema.cpp
  config/scene_overrides.cpp
  config/text_match.cpp
  registry/registry.cpp
  io/vtk_writer.cpp
  io/run_summary.cpp
  scene/scene.cpp
  sim/simulation.cpp
  sim/simulation_2d.cpp
  sim/simulation_3d.cpp
)
target_include_directories(sph_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sph_core PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog fmt::fmt OpenMP::OpenMP_CXX)
add_dependencies(sph_core sph_provenance)
target_include_directories(sph_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(sph_core PRIVATE
  SPH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  SPH_CXX_FLAGS="${SPH_CXX_FLAGS}")
