add_executable(sph main.cpp bench.cpp)
target_link_libraries(sph PRIVATE sph_core CLI11::CLI11)
# The installed command finds libsph.so next to it (bin/../lib).
set_target_properties(sph PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS sph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
