// fluid_node: the pressure-based finite-volume flow solver as a coupled node (docs/fluid.md).
#include <spdlog/spdlog.h>

#include "partita/fluid/fluid_node_solver.hpp"

int main(int argc, char** argv) {
  const partita::NodeOptions options =
      partita::parse_node_command_line(argc, argv, "Partita fluid node: incompressible Navier-Stokes, SIMPLE/PISO");
  try {
    partita::fluid::FluidNodeSolver solver(partita::node_section(options), options.instance,
                                           options.check_only ? std::string() : options.output_dir);
    return partita::run_node(solver, options);
  } catch (const partita::ConfigError& e) {
    spdlog::error("{}: {}", options.instance, e.what());
    return 2;
  }
}
