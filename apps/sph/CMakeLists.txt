add_executable(sph main.cpp $<TARGET_OBJECTS:sph_plugins>)
target_link_libraries(sph PRIVATE sph_core CLI11::CLI11)
install(TARGETS sph RUNTIME DESTINATION bin)
