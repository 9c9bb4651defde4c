# The framework library libsph.so: particle storage, neighbour search, scene loading,
# the right-hand side, the time loop, output and (plugins/CMakeLists.txt) the built-in
# plugins. Shared, so that the `sph` command and a plugin library loaded into it at run
# time (a scene's `plugins:` key) use one copy of the registry code.
add_library(sph_core SHARED
  config/yaml_schema.cpp
  config/scene_overrides.cpp
  config/text_match.cpp
  registry/registry.cpp
  registry/plugin_loader.cpp
  io/vtk_writer.cpp
  io/run_summary.cpp
  io/checkpoint.cpp
  io/append_file.cpp
  io/partial_file.cpp
  io/point_file.cpp
  scene/scene.cpp
  scene/shapes.cpp
  sim/simulation.cpp
  sim/simulation_2d.cpp
  sim/simulation_3d.cpp
  sweep/sweep_file.cpp
  sweep/run_metrics.cpp
)
add_library(sph::sph ALIAS sph_core)
# Calls inside the library bind locally (as in a static build): no PLT detour for
# functions no plugin is meant to replace.
target_compile_options(sph_core PRIVATE -fno-semantic-interposition)
set_target_properties(sph_core PROPERTIES
  OUTPUT_NAME sph
  EXPORT_NAME sph
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_features(sph_core PUBLIC cxx_std_20)
target_include_directories(sph_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sph>)
target_link_libraries(sph_core PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog fmt::fmt OpenMP::OpenMP_CXX
                               PRIVATE ${CMAKE_DL_LIBS})
# A plugin compiles the framework's headers (State, kernels, Eigen vectors) itself: it
# gets the flags that change their code or layout, so both sides agree. In the build
# tree every target has them already (top-level add_compile_options).
target_compile_options(sph_core INTERFACE $<INSTALL_INTERFACE:${SPH_ABI_FLAGS}>)
add_dependencies(sph_core sph_provenance)
target_include_directories(sph_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(sph_core PRIVATE
  SPH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  SPH_CXX_FLAGS="${SPH_CXX_FLAGS}")

install(TARGETS sph_core EXPORT sphTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sph)
# Headers keep their paths: #include "core/registry/registry.hpp".
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sph/core
  FILES_MATCHING PATTERN "*.hpp")
