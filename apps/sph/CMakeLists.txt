add_executable(sph main.cpp bench.cpp sweep.cpp)
target_link_libraries(sph PRIVATE sph_core CLI11::CLI11)
# The installed command finds libsph.so next to it (bin/../lib).
set_target_properties(sph PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS sph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `sph sweep` draws its charts with apps/sweep/sweep_charts.py (Debian's python3 with
# numpy and matplotlib): from the source tree, or installed beside the command.
target_compile_definitions(sph PRIVATE SPH_SWEEP_CHARTS="${PROJECT_SOURCE_DIR}/apps/sweep/sweep_charts.py")
install(FILES ${PROJECT_SOURCE_DIR}/apps/sweep/sweep_charts.py DESTINATION ${CMAKE_INSTALL_DATADIR}/sph)
