add_library(partita_coupling STATIC
  src/acceleration.cpp
  src/case_file.cpp
  src/dds_session.cpp
  src/node_runtime.cpp
  src/sample_check.cpp)
target_include_directories(partita_coupling PUBLIC include)
target_link_libraries(partita_coupling PUBLIC partita_contract Eigen3::Eigen yaml-cpp spdlog::spdlog fmt::fmt
  CLI11::CLI11)
target_compile_definitions(partita_coupling PRIVATE PARTITA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(partita_coupling PRIVATE ${PARTITA_WARNINGS})
