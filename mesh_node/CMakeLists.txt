add_library(partita_mesh STATIC src/grid.cpp)
target_include_directories(partita_mesh PUBLIC include)
target_link_libraries(partita_mesh PUBLIC Eigen3::Eigen fmt::fmt)
target_compile_options(partita_mesh PRIVATE ${PARTITA_WARNINGS})
