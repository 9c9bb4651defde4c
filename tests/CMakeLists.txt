# Unit, physics and validation tests (doctest), run by ctest:
#   ctest -L unit          fast checks of the registry, scene validation, neighbour search, kernel
#   ctest -L physics       short simulations checked against analytic results
#   ctest -L validation    the thesis' cases against published data (long)
#   ctest -L reliability   health checks, exit codes, kill and resume, the fuzzer's finds, sweeps
#   ctest -L matrix        the correction matrix: configs/sweeps/ci_matrix.yaml through `sph sweep --check`
find_package(doctest REQUIRED)

# One doctest main shared by every test executable.
add_library(sph_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(sph_doctest_main PUBLIC doctest::doctest)

# sph_test(NAME LABEL): builds tests/NAME.cpp against libsph (core and built-in plugins) and
# doctest, and registers it with ctest under LABEL.
function(sph_test NAME LABEL)
  add_executable(${NAME} ${NAME}.cpp $<TARGET_OBJECTS:sph_doctest_main>)
  target_link_libraries(${NAME} PRIVATE sph_core doctest::doctest)
  target_compile_definitions(${NAME} PRIVATE SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${NAME} COMMAND ${NAME} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${NAME} PROPERTIES LABELS ${LABEL} TIMEOUT 1800)
  # One build target per label (`cmake --build build --target tests_unit`): the
  # sanitizer build of scripts/check_code.sh builds only the unit tests, in parallel.
  if(NOT TARGET tests_${LABEL})
    add_custom_target(tests_${LABEL})
  endif()
  add_dependencies(tests_${LABEL} ${NAME})
endfunction()

sph_test(test_registry unit)
sph_test(test_point_file unit)
sph_test(test_shapes unit)
sph_test(test_neighbours unit)
sph_test(test_kernel unit)

# Physics and validation tests (added separately):
sph_test(test_still_tank physics)
sph_test(test_scene_features physics)
sph_test(test_dambreak_box validation)
sph_test(test_determinism physics)
sph_test(test_configs_smoke smoke)
sph_test(test_run_output smoke)
sph_test(test_kernels_all unit)
sph_test(test_density_corrections unit)
sph_test(test_pair_terms unit)
sph_test(test_periodic physics)
sph_test(test_tensile_lattice physics)
sph_test(test_golden unit)
sph_test(test_energy physics)
sph_test(test_kernel_correction unit)
sph_test(test_taylor_green physics)
sph_test(test_integrators unit)
sph_test(test_walls physics)
sph_test(test_kept_lists physics)
sph_test(test_riemann physics)
sph_test(test_shifting physics)
sph_test(test_wall_friction physics)
sph_test(test_measurements physics)
sph_test(test_validation_front validation)
sph_test(test_health reliability)
sph_test(test_fuzz_regressions reliability)
sph_test(test_sweep_file unit)

# The out-of-tree plugin example, built against an installed copy of the framework and
# run (tests/test_out_of_tree_plugin.sh). Needs the whole build (sph, libsph.so) installed.
add_test(NAME test_out_of_tree_plugin
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_out_of_tree_plugin.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                 ${CMAKE_CXX_COMPILER} ${CMAKE_COMMAND})
set_tests_properties(test_out_of_tree_plugin PROPERTIES LABELS smoke TIMEOUT 600)

# Kill and resume: a run killed with SIGKILL at a random moment resumes to the same bits
# (tests/test_resume.sh); SIGTERM stops it with a checkpoint and exit code 5.
add_test(NAME test_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_resume.sh $<TARGET_FILE:sph> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/resume)
set_tests_properties(test_resume PROPERTIES LABELS reliability TIMEOUT 600)
# The command's exit codes and messages for bad input, failures and bad output folders.
add_test(NAME test_exit_codes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_exit_codes.sh $<TARGET_FILE:sph> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/exit_codes)
set_tests_properties(test_exit_codes PROPERTIES LABELS reliability TIMEOUT 300)

# sph_sweep_test(NAME SWEEP LABEL): `sph sweep configs/sweeps/SWEEP.yaml -j 2 --check` as a
# test, into a fresh folder each time (a rebuilt `sph` must not reuse an earlier build's
# finished runs).
function(sph_sweep_test NAME SWEEP LABEL)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${SWEEP})
  add_test(NAME ${NAME} COMMAND sh -c "rm -rf '${dir}' && exec '$<TARGET_FILE:sph>' sweep \
'${PROJECT_SOURCE_DIR}/configs/sweeps/${SWEEP}.yaml' -j 2 --check --no-charts -o '${dir}'")
  set_tests_properties(${NAME} PROPERTIES LABELS ${LABEL} TIMEOUT 1800)
endfunction()

# The correction matrix (configs/sweeps/ci_matrix.yaml): every plugin of every slot, and
# every density filter or diffusion term x viscosity, on the coarse box, as one sweep; it
# fails if a run does not complete with no particle out, or its front error rises above the
# committed one (configs/sweeps/ci_matrix.expected.csv).
sph_sweep_test(test_ci_matrix ci_matrix matrix)
# Every plugin in 3D (configs/sweeps/plugins_3d.yaml): each one at a time on the small 3D
# dam break, which must complete with no particle out and keep its committed front error.
sph_sweep_test(test_plugins_3d plugins_3d matrix)
# Each failure cause triggered by a short run and reported with that cause, and the same
# run with the cure completing (configs/sweeps/causes.yaml).
sph_sweep_test(test_causes causes reliability)

# `sph sweep`: a small sweep run, interrupted (SIGINT, SIGKILL) and resumed without redoing
# finished runs; --check's exit code; a bad sweep file's message (tests/test_sweep.sh).
add_test(NAME test_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.sh $<TARGET_FILE:sph> ${PROJECT_SOURCE_DIR}
                                 ${CMAKE_CURRENT_BINARY_DIR}/sweep)
set_tests_properties(test_sweep PROPERTIES LABELS reliability TIMEOUT 900)

# Every scene in configs/ and every validation run through `sph check`, whose tank check
# needs every wall row on its face (tests/test_scene_walls.py).
add_test(NAME test_scene_walls COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_walls.py
                                       $<TARGET_FILE:sph> ${PROJECT_SOURCE_DIR})
set_tests_properties(test_scene_walls PROPERTIES LABELS reliability TIMEOUT 300)

# The red-team cases (tests/redteam/*.case, docs/reliability.md): hostile and careless
# input over every input path, each with its exit code and message.
add_test(NAME test_redteam COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/redteam/run.sh $<TARGET_FILE:sph> ${PROJECT_SOURCE_DIR}
                                   ${CMAKE_CURRENT_BINARY_DIR}/redteam)
set_tests_properties(test_redteam PROPERTIES LABELS reliability TIMEOUT 600)
