description: >
  Two mass-spring oscillators joined by a spring, one on each side of the fluid-structure
  contract, coupled implicitly with IQN-ILS. The exact and monolithic solutions are known
  (docs/oscillators.md), so this case checks the whole coupling chain.
time:
  dt: 0.01
  steps: 500
coupling:
  scheme: implicit
  order: [fluid, structure]
  predictor: linear
  acceleration:
    method: iqn-ils
    omega: 0.5
    reuse: 4
  convergence:
    fields: [StructuralDisplacement/interface, StructuralLoads/interface]
    absolute: 1.0e-12
    max_iterations: 30
run:
  progress: [structure.x, fluid.x]
nodes:
  fluid:
    executable: oscillator_node
    role: fluid
    side: fluid
    mass: 1.0
    stiffness: 40.0
    coupling_stiffness: 60.0
    initial_displacement: 1.0
  structure:
    executable: oscillator_node
    role: structure
    side: structure
    mass: 0.5
    stiffness: 25.0
    initial_velocity: 0.0
