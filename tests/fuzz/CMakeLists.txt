# libFuzzer target for the scene loader (scripts/check_code.sh runs it for a bounded
# time): YAML text in, a Scene or a SceneError out; anything else (another exception, a
# crash, a sanitizer report, a hang) is a bug, and its input goes to regressions/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
set(loader
  ${PROJECT_SOURCE_DIR}/core/config/yaml_schema.cpp
  ${PROJECT_SOURCE_DIR}/core/config/scene_overrides.cpp
  ${PROJECT_SOURCE_DIR}/core/config/text_match.cpp
  ${PROJECT_SOURCE_DIR}/core/registry/registry.cpp
  ${PROJECT_SOURCE_DIR}/core/registry/plugin_loader.cpp
  ${PROJECT_SOURCE_DIR}/core/scene/scene.cpp
  ${PROJECT_SOURCE_DIR}/plugins/builtin_plugins.cpp)
add_executable(fuzz_scene fuzz_scene.cpp ${loader})
target_include_directories(fuzz_scene PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                                          -fno-omit-frame-pointer -g -O1)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_scene PRIVATE Eigen3::Eigen yaml-cpp spdlog::spdlog fmt::fmt OpenMP::OpenMP_CXX
                                         ${CMAKE_DL_LIBS})
