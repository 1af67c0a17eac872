add_library(partita_fluid STATIC src/fv_mesh.cpp src/ldu.cpp src/flow_solver.cpp)
target_include_directories(partita_fluid PUBLIC include)
target_link_libraries(partita_fluid PUBLIC partita_mesh)
target_compile_options(partita_fluid PRIVATE ${PARTITA_WARNINGS})
