add_executable(partita_unit_tests unit/test_acceleration.cpp unit/test_contract_checks.cpp unit/test_newmark.cpp
  unit/test_structure.cpp unit/test_structure_case.cpp unit/test_interface.cpp unit/test_mesh.cpp
  unit/test_mesh_deformation.cpp unit/test_agard_beam.cpp unit/test_plate.cpp)
target_link_libraries(partita_unit_tests PRIVATE partita_coordinator_lib partita_oscillator partita_structure
  partita_interface partita_mesh
  GTest::gtest_main)
target_compile_options(partita_unit_tests PRIVATE ${PARTITA_WARNINGS})
target_compile_definitions(partita_unit_tests PRIVATE PARTITA_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
include(GoogleTest)
gtest_discover_tests(partita_unit_tests PROPERTIES LABELS unit)

add_executable(inject_sample tools/inject_sample.cpp)
target_link_libraries(inject_sample PRIVATE partita_coupling)
target_compile_options(inject_sample PRIVATE ${PARTITA_WARNINGS})
add_executable(inject_control tools/inject_control.cpp)
target_link_libraries(inject_control PRIVATE partita_coupling)
target_compile_options(inject_control PRIVATE ${PARTITA_WARNINGS})

# Debian's interpreter, which has python3-numpy and python3-yaml (not a pyenv one on PATH).
set(Python3_EXECUTABLE /usr/bin/python3)
# Multi-process tests over DDS; each launches real processes through scripts/partita.
function(partita_python_test name label)
  add_test(NAME ${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/integration/${name}.py)
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 600
    ENVIRONMENT "PARTITA_BIN=${CMAKE_BINARY_DIR}/bin;PYTHONDONTWRITEBYTECODE=1")
endfunction()
partita_python_test(test_oscillator_coupling verification)
partita_python_test(test_failures integration)
partita_python_test(test_isolation integration)
partita_python_test(test_multihost integration)
partita_python_test(test_restart integration)
partita_python_test(test_intruder integration)
partita_python_test(test_security integration)
partita_python_test(test_sdk integration)
set_tests_properties(test_sdk PROPERTIES SKIP_RETURN_CODE 77)
partita_python_test(test_cyclone_node integration)
set_tests_properties(test_cyclone_node PROPERTIES SKIP_RETURN_CODE 77)
partita_python_test(test_case_reader unit)
partita_python_test(test_structure_alternatives verification)
partita_python_test(test_damping_estimator unit)
partita_python_test(test_flutter verification)
partita_python_test(test_interface_chain verification)
# A rigid mode of a plate-like point cloud moves the CFD wall rigidly (structure -> spline -> mesh -> fluid VTK).
partita_python_test(test_rigid_surface_motion verification)
partita_python_test(test_mesh_chain verification)
partita_python_test(test_agard_yates_modes integration)
# The AGARD-like plate in the structure node and in CalculiX (S8R, S4): 4 modes within 1 %; skipped (77) without ccx.
partita_python_test(test_calculix_plate verification)
set_tests_properties(test_calculix_plate PROPERTIES SKIP_RETURN_CODE 77)

# Flow-solver verification (steady and unsteady solutions against references).
add_executable(partita_fluid_verification fluid/test_fluid_verification.cpp)
target_link_libraries(partita_fluid_verification PRIVATE partita_fluid GTest::gtest_main)
target_compile_definitions(partita_fluid_verification PRIVATE PARTITA_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/reference")
target_compile_options(partita_fluid_verification PRIVATE ${PARTITA_WARNINGS})
gtest_discover_tests(partita_fluid_verification PROPERTIES LABELS verification TIMEOUT 900)
add_executable(partita_fluid_unit fluid/test_fluid_unit.cpp fluid/test_foam_mesh.cpp fluid/test_flow_models.cpp)
target_link_libraries(partita_fluid_unit PRIVATE partita_fluid GTest::gtest_main)
target_compile_options(partita_fluid_unit PRIVATE ${PARTITA_WARNINGS})
gtest_discover_tests(partita_fluid_unit PROPERTIES LABELS unit)
partita_python_test(test_fluid_node integration)
partita_python_test(test_cylinder verification)
partita_python_test(test_channel_cylinder verification)
partita_python_test(test_agard integration)
partita_python_test(test_case_derivation integration)
partita_python_test(test_compressible_node integration)
# NACA 0012, Euler, M 0.5 and 0.8: lift and drag against Vassberg & Jameson's grid-converged solutions.
partita_python_test(test_airfoil verification)
partita_python_test(test_pitching_airfoil verification)
# AGARD 445.6 at Mach 0.96, Euler, Yates' modes, xcoarse grid: the flutter mode near the measured flutter point.
partita_python_test(test_agard_flutter verification)
# OpenFOAM's checkMesh on the exported wing; skipped (77) without OpenFOAM.
partita_python_test(test_foam_mesh integration)
set_tests_properties(test_foam_mesh PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(test_cylinder PROPERTIES TIMEOUT 1500)

# Compressible flow solver against exact and published solutions.
add_executable(partita_compressible_verification fluid/test_compressible.cpp)
target_link_libraries(partita_compressible_verification PRIVATE partita_fluid GTest::gtest_main)
target_compile_options(partita_compressible_verification PRIVATE ${PARTITA_WARNINGS})
target_compile_definitions(partita_compressible_verification PRIVATE PARTITA_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/reference")
gtest_discover_tests(partita_compressible_verification PROPERTIES LABELS "verification;compressible" TIMEOUT 900)

# The readers of user files and the sample checks under libFuzzer for a bounded time
# (scripts/fuzz builds a clang copy in build/fuzz; a fixed seed and number of inputs, the same on every machine): SKIPPED without clang.
add_test(NAME fuzz_readers COMMAND ${CMAKE_SOURCE_DIR}/scripts/fuzz)
set_tests_properties(fuzz_readers PROPERTIES LABELS fuzz TIMEOUT 1800 SKIP_RETURN_CODE 77)

# The house rules of the layout (arrows point down; solvers see no DDS): docs/architecture.md.
add_test(NAME layout_rules COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py
  ${PROJECT_SOURCE_DIR})
set_tests_properties(layout_rules PROPERTIES LABELS unit)
