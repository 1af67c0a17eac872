description: >
  Quasi-1-D converging-diverging nozzle with a normal shock (issue 16; docs/fluid.md): a
  channel 4 long, one cell high and 0.1 deep between slip walls, its height (so its area)
  A(x) = 1 + (x/4 - 1/2)^2 (throat 1 at x = 2, inlet and exit 1.25), air from a
  total-pressure inlet (p0 = 1e5 Pa, T0 = 300 K) to a static-pressure outlet at
  p_e/p0 = 0.78686, the exit pressure that puts the normal shock at x = 3.0 by the
  isentropic area-Mach and normal-shock relations (Anderson, Modern Compressible Flow,
  eqs 5.20, 3.57, 3.59, 3.63): M 1.291 ahead of it, exit Mach 0.570. The fluid node alone,
  Euler, SIMPLEC, marched in time at an acoustic Courant number of about 100 to the
  steady state; tests/integration/test_compressible_node.py finds the shock in the last
  VTK file.
time:
  dt: 0.01152                   # acoustic Courant number (|u| + c) dt / dx about 100
  steps: 1500
coupling:
  scheme: serial-explicit
  order: [fluid]
run:
  progress: [fluid.outer_iterations, fluid.max_mach, fluid.continuity]
nodes:
  fluid:
    executable: fluid_node
    role: fluid
    surface_mesh: nozzle
    grid:
      generator: nozzle
      x: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0,
          2.1, 2.2, 2.3, 2.4, 2.5, 2.6, 2.7, 2.8, 2.9, 3.0, 3.1, 3.2, 3.3, 3.4, 3.5, 3.6, 3.7, 3.8, 3.9, 4.0]
      height: [1.25, 1.225625, 1.2025, 1.180625, 1.16, 1.140625, 1.1225, 1.105625, 1.09, 1.075625, 1.0625,
               1.050625, 1.04, 1.030625, 1.0225, 1.015625, 1.01, 1.005625, 1.0025, 1.000625, 1.0,
               1.000625, 1.0025, 1.005625, 1.01, 1.015625, 1.0225, 1.030625, 1.04, 1.050625, 1.0625,
               1.075625, 1.09, 1.105625, 1.1225, 1.140625, 1.16, 1.180625, 1.2025, 1.225625, 1.25]
      depth: 0.1
      points: [101, 2, 2]
      faces: {i-min: "inlet:inlet", i-max: "outlet:outlet", j-min: slip, j-max: slip, k-min: slip, k-max: slip}
    flow:
      model: compressible
      inviscid: true
      outer_iterations: 20
    patches:
      inlet: {condition: total-inlet, velocity: [1, 0, 0], pressure: 1.0e5, temperature: 300}
      outlet: {condition: static-outlet, pressure: 78686.0}
    initial: {velocity: [0, 0, 0], pressure: 78686.0, temperature: 300}
    reference: {velocity: 100.0, area: 0.125, length: 4.0}
    output: {vtk_every: 500}
