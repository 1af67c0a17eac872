add_library(partita_aero STATIC src/strip_aero.cpp src/surface_piston.cpp)
target_include_directories(partita_aero PUBLIC include)
target_link_libraries(partita_aero PUBLIC partita_coupling)
target_compile_options(partita_aero PRIVATE ${PARTITA_WARNINGS})

add_executable(aero_node aero_node.cpp)
target_link_libraries(aero_node PRIVATE partita_aero)
target_compile_options(aero_node PRIVATE ${PARTITA_WARNINGS})
