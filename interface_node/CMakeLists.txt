add_library(partita_interface STATIC src/surface.cpp src/beam_transfer.cpp src/rbf_mapping.cpp)
target_include_directories(partita_interface PUBLIC include)
target_link_libraries(partita_interface PUBLIC Eigen3::Eigen fmt::fmt)
target_compile_options(partita_interface PRIVATE ${PARTITA_WARNINGS})
