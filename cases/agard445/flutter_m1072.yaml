description: >
  AGARD 445.6 weakened model 3 at Mach 1.072 in Euler flow with Yates' five modes (issue:
  the AGARD flutter boundary): the fluid node (compressible, BDF2 with the second-order
  GCL, outer iterations converged to 1e-6 each step) on the mesh node's moving O-H grid ->
  interface (thin-plate spline between the CFD wall and the 121 modal points) ->
  structure (cases/agard445/yates_modes.txt, modal Newmark, no structural damping) ->
  interface -> mesh node -> fluid. Yates' test point: density 0.0551 kg/m^3 (mass ratio
  259.59), speed of sound 321.5 m/s, so U = 344.7 m/s and q = 3273 Pa, the measured
  flutter point (FSI 0.32; U derived from the FSI). The wing starts from its rigid steady solution (pseudo-steps
  at step 0) with a modal velocity in the first bending and torsion modes. A sweep keeps
  the Mach number and density and varies the speed (the speed of sound follows as U/M);
  the interface's free_stream_pressure (rho (U/M)^2 / 1.4) must follow it (docs/flutter.md:
  scripts/flutter_sweep --parameter nodes.fluid.free_stream.speed --also ...).
  Time step: 100 steps per cycle at 14 Hz (the flutter frequency was not published for this
  point; M 0.96's), 0.40 s = 5.6 cycles. Other grids: --set nodes.fluid.grid.level=xcoarse (the fluid's and the mesh
  node's grid are one YAML node).
time:
  dt: 0.0007143
  steps: 560
coupling:
  scheme: serial-explicit
  order: [interface.displacements, mesh, fluid, interface.loads, structure]
  predictor: linear
run:
  progress: [structure.z1, structure.z2, fluid.cl, fluid.outer_iterations]
  step_timeout: 900             # step 0 holds the rigid wing's pseudo-steps
nodes:
  mesh:
    executable: mesh_node
    role: mesh
    surface_mesh: wing
    volume_mesh: wing_grid
    grid: &grid
      generator: wing
      level: coarse
      trailing_edge_blend: 0.04   # the trailing-edge fan over a few columns: the coarse grid's steps converge (docs/benchmarks.md)
      far_field: 40               # root chords; at 10 the coupled mode's FSI is 7 % lower (docs/flutter.md)
    deformation: {beta: 0.015625, facmin: 50}
    quality: {min_volume_ratio: 0.05}
  fluid:
    executable: fluid_node
    role: fluid
    surface_mesh: wing
    volume_mesh: wing_grid
    grid: *grid
    flow:
      model: compressible
      inviscid: true
      time_scheme: bdf2
      outer_iterations: 40
      outer_tolerance: 1.0e-5    # at 1e-6 every step ran to 40: the momentum residual stalls at 4-6e-6
                                 # in cells just behind the tip's trailing edge (docs/flutter.md)
    free_stream: {mach: 1.072, speed: 344.7, density: 0.0551, angle_of_attack: 0.0}   # a = U / M = 321.5 m/s
    initial: {pseudo_steps: 300, pseudo_courant: 200}
    reference: {area: 0.3532, length: 0.5587, moment_centre: [0.27935, 0, 0], moment_axis: [0, 1, 0]}
    output: {vtk_every: 0}
  interface:
    executable: interface_node
    role: interface
    surface_mesh: wing
    structural_mesh: yates
    method: thin-plate-spline
    free_stream_pressure: 4069.3   # rho a^2 / gamma at the test point
    sides: {upper: upper, lower: lower}
  structure:
    executable: structure_node
    role: structure
    model: modal-file
    modal_file: yates_modes.txt
    mesh_id: yates
    damping: {modal: 0.0}
    initial:
      modal_velocity: [0.05, 0.05, 0.0, 0.0, 0.0]
