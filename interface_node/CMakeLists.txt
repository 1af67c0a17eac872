add_library(partita_interface STATIC src/surface.cpp src/beam_transfer.cpp src/rbf_mapping.cpp src/interface_solver.cpp)
target_include_directories(partita_interface PUBLIC include)
target_link_libraries(partita_interface PUBLIC partita_coupling Eigen3::Eigen fmt::fmt)
target_compile_options(partita_interface PRIVATE ${PARTITA_WARNINGS})

add_executable(interface_node interface_node.cpp)
target_link_libraries(interface_node PRIVATE partita_interface)
target_compile_options(interface_node PRIVATE ${PARTITA_WARNINGS})
