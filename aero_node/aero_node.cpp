// aero_node: reduced-order aerodynamics (strip theory, piston theory) in place of fluid_node.
#include <spdlog/spdlog.h>

#include "partita/aero/strip_aero.hpp"

int main(int argc, char** argv) {
  const partita::NodeOptions options = partita::parse_node_command_line(
      argc, argv, "Partita aerodynamics node: thin-airfoil strip theory or piston theory");
  try {
    partita::aero::StripAerodynamics solver(partita::aero::read_aero_parameters(partita::node_section(options)));
    return partita::run_node(solver, options);
  } catch (const partita::ConfigError& e) {
    spdlog::error("{}: {}", options.instance, e.what());
    return 2;
  }
}
