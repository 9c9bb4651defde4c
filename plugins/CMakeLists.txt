# Built-in plugins. An OBJECT library plus one explicit registration list
# (builtin_plugins.cpp): no self-registering static can be dropped by the linker.
add_library(sph_plugins OBJECT
  builtin_plugins.cpp
)
target_link_libraries(sph_plugins PUBLIC sph_core)
