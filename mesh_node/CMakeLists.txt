add_library(partita_mesh STATIC src/grid.cpp src/vtk.cpp src/generators.cpp src/deformation.cpp)
target_include_directories(partita_mesh PUBLIC include)
target_link_libraries(partita_mesh PUBLIC partita_coupling Eigen3::Eigen fmt::fmt yaml-cpp)
target_compile_options(partita_mesh PRIVATE ${PARTITA_WARNINGS})
