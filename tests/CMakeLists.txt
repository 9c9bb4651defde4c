# Unit, physics and validation tests (doctest), run by ctest:
#   ctest -L unit          fast checks of the registry, scene validation, neighbour search, kernel
#   ctest -L physics       short simulations checked against analytic results
#   ctest -L validation    the thesis' cases against published data (long)
#   ctest -L reliability   health checks, exit codes, kill and resume, the fuzzer's finds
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
sph_test(test_neighbours unit)
sph_test(test_kernel unit)

# Physics and validation tests (added separately):
sph_test(test_still_tank physics)
sph_test(test_dambreak_box validation)
sph_test(test_determinism physics)
sph_test(test_configs_smoke smoke)
sph_test(test_run_output smoke)
sph_test(test_kernels_all unit)
sph_test(test_density_corrections unit)
sph_test(test_pair_terms unit)
sph_test(test_option_matrix matrix)
sph_test(test_periodic physics)
sph_test(test_tensile_lattice physics)
sph_test(test_golden unit)
sph_test(test_energy physics)
sph_test(test_kernel_correction unit)
sph_test(test_taylor_green physics)
sph_test(test_integrators unit)
sph_test(test_walls physics)
sph_test(test_riemann physics)
sph_test(test_shifting physics)
sph_test(test_measurements physics)
sph_test(test_validation_front validation)
sph_test(test_health reliability)
sph_test(test_fuzz_regressions reliability)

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
