add_executable(bench_transport bench_transport.cpp)
target_link_libraries(bench_transport PRIVATE partita_coupling benchmark::benchmark)
target_compile_options(bench_transport PRIVATE ${PARTITA_WARNINGS})

add_executable(bench_structure bench_structure.cpp)
target_link_libraries(bench_structure PRIVATE partita_structure benchmark::benchmark)
target_compile_options(bench_structure PRIVATE ${PARTITA_WARNINGS})

add_executable(bench_interface bench_interface.cpp)
target_link_libraries(bench_interface PRIVATE partita_interface benchmark::benchmark)
target_compile_options(bench_interface PRIVATE ${PARTITA_WARNINGS})

add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE partita_mesh benchmark::benchmark)
target_compile_options(bench_mesh PRIVATE ${PARTITA_WARNINGS})

add_executable(bench_cavity3d bench_cavity3d.cpp)
target_link_libraries(bench_cavity3d PRIVATE partita_fluid)
target_compile_options(bench_cavity3d PRIVATE ${PARTITA_WARNINGS})
