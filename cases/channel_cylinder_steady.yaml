description: >
  Schäfer & Turek (1996) benchmark 2D-1: cases/channel_cylinder.yaml at an inflow peak of
  0.3 (mean 0.2): Re = 20, a steady flow. The steady start (SIMPLE at its default
  relaxation 0.7 / 0.3, initial.steady_iterations) gives it at step 0; the PISO steps
  after it must keep it. Default flow settings throughout. Published: C_D 5.57-5.59, C_L 0.0104-0.0110 (docs/fluid.md).
base: channel_cylinder.yaml
unset: nodes.fluid.flow  # the default flow settings: PISO steps after the SIMPLE start
time:
  dt: 0.01
  steps: 20
nodes:
  fluid:
    patches:
      inlet: {velocity: {expression: ["1.2 * y * (0.41 - y) / 0.41^2", "0", "0"]}}
    reference: {velocity: 0.2, area: 0.01, length: 0.1, lift_direction: [0, 1, 0], drag_direction: [1, 0, 0],
                moment_centre: [0.2, 0.2, 0], moment_axis: [0, 0, 1], patches: ["cylinder-*"]}
    flow: {density: 1.0, viscosity: 0.001}
    initial: {steady_iterations: 5000, steady_tolerance: 1.0e-7}
