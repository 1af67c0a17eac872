description: >
  The Sod shock tube (Sod 1978; ../shared/reference/cfd.md): air-like gas (gamma 1.4, R = 1)
  at rest, (rho, p) = (1, 1) left of x = 0.5 and (0.125, 0.1) right of it, 200 cells, to
  t = 0.2 — the fluid node alone with the compressible model (Euler, SIMPLEC, backward
  Euler at Courant 0.5 on the shock speed). The VTK series holds density, velocity,
  pressure, temperature and Mach number; tests/fluid compares the same run with the
  exact Riemann solution (docs/fluid.md).
time:
  dt: 0.00142857142857        # 140 steps: Courant 0.5 on the shock speed 1.75
  steps: 140
coupling:
  scheme: serial-explicit
  order: [fluid]
run:
  progress: [fluid.outer_iterations, fluid.max_mach, fluid.continuity]
nodes:
  fluid:
    executable: fluid_node
    role: fluid
    surface_mesh: tube
    grid:
      generator: box
      points: [201, 2, 2]
      lengths: [1.0, 0.02, 0.02]
      faces: {i-min: "wall:left", i-max: "wall:right", j-min: slip, j-max: slip, k-min: slip, k-max: slip}
    flow:
      model: compressible
      inviscid: true
      gas: {gamma: 1.4, R: 1.0}
      outer_iterations: 50
      outer_tolerance: 1.0e-6
    initial:
      velocity: [0, 0, 0]
      pressure: 1.0
      temperature: 1.0                 # rho = p / (R T) = 1
      split: {normal: [1, 0, 0], offset: 0.5, pressure: 0.1, temperature: 0.8}   # rho = 0.125
    reference: {velocity: 1.0, area: 0.0004, length: 1.0}
    output: {vtk_every: 35}
