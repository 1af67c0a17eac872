description: >
  Laminar flow around a cylinder in a channel, Schäfer & Turek (1996) benchmark 2D-2:
  a 2.2 x 0.41 channel, a cylinder of diameter 0.1 at (0.2, 0.2), a parabolic inflow of
  peak 1.5 (mean 1), nu = 0.001: Re = 100, periodic vortex shedding. The fluid node alone
  on the project's own twelve-block channel-cylinder grid (4 983 cells). BDF2 with SIMPLEC
  iterated to convergence each step (8 outer iterations, as fast here as PISO): PISO's
  lagged convecting flux is first order in time whatever the time scheme, and at this
  time step raised the lift amplitude by 15 % (docs/fluid.md). Published: C_D max
  3.22-3.24, C_L max 0.99-1.01, St 0.295-0.305.
time:
  dt: 0.002
  steps: 3200
coupling:
  scheme: serial-explicit
  order: [fluid]
run:
  progress: [fluid.cd_cylinder, fluid.cl_cylinder, fluid.courant]
nodes:
  fluid:
    executable: fluid_node
    role: fluid
    surface_mesh: channel
    grid:
      generator: channel-cylinder
      box: 0.15
      quarter: 24
      radial: 24
      downstream: 64
      first_spacing: 0.002
    flow:
      density: 1.0
      viscosity: 0.001
      time_scheme: bdf2
      algorithm: simple
      consistent: true
      relax_velocity: 0.9
      relax_pressure: 1.0
      outer_iterations: 30
      outer_tolerance: 1.0e-5
    patches:
      inlet: {velocity: {expression: ["6 * y * (0.41 - y) / 0.41^2", "0", "0"]}}
    reference: {velocity: 1.0, area: 0.01, length: 0.1, lift_direction: [0, 1, 0], drag_direction: [1, 0, 0],
                moment_centre: [0.2, 0.2, 0], moment_axis: [0, 0, 1], patches: ["cylinder-*"]}
    force_groups: {cylinder: ["cylinder-*"], channel: ["bottom-*", "top-*"]}
    output: {vtk_every: 0}
