description: >
  The flexible AGARD 445.6 wing (weakened model 3) at 1 degree angle of attack in
  incompressible laminar flow, the seed's first coupled result (chapter 5): the fluid node
  (PISO on the mesh node's moving eight-block grid) -> interface (pressures to beam loads)
  -> structure (the beam of scripts/agard_beam, all 30 modes, modal Newmark) -> interface
  (rigid links) -> mesh node (master/slave + TFI) -> fluid. Five processes over DDS under
  the coordinator. Air at Re 3.66e5 on the root chord (the seed's). The README's main job;
  docs/agard.md. Other angles: agard445/aoa3.yaml, aoa5.yaml; implicit coupling:
  aoa1_implicit.yaml; grids: --set nodes.mesh.grid.level=medium --set time.dt=5e-5 (the
  fluid node's grid is the same YAML node; PISO diverges at 1e-4 on the medium grid).
time:
  dt: 0.0002                   # Courant number 2.1 in the smallest cells (docs/agard.md)
  steps: 3000                  # 0.6 s, 10 root chords of travel
coupling:
  scheme: serial-explicit
  order: [interface.displacements, mesh, fluid, interface.loads, structure]
  predictor: linear
run:
  progress: [fluid.cl, fluid.courant, structure.tip_deflection, structure.static_residual_mean]
postprocess: [scripts/agard_plots]   # PNG plots and CSV tables in <output>/plots
nodes:
  mesh:
    executable: mesh_node
    role: mesh
    surface_mesh: wing
    volume_mesh: wing_grid
    grid: &grid
      generator: wing          # AGARD 445.6 planform and NACA 65A004 section by default
      level: coarse
    deformation: {beta: 0.015625, facmin: 50}
    quality: {min_volume_ratio: 0.05}
  fluid:
    executable: fluid_node
    role: fluid
    surface_mesh: wing
    volume_mesh: wing_grid
    grid: *grid
    flow:
      density: 1.225
      viscosity: 1.789e-5      # air; Re = 1.225 * 9.567 * 0.5587 / 1.789e-5 = 3.66e5
      algorithm: piso
      correctors: 4
      pressure_solver: {tolerance: 1.0e-8}   # C_L within 1e-4 of 1e-10's, 25 % cheaper
      threads: 1               # 2 only pays on an otherwise idle machine (docs/agard.md)
    free_stream: {speed: 9.567, angle_of_attack: 1.0}
    reference: {area: 0.3532, length: 0.5587, moment_centre: [0.27935, 0, 0], moment_axis: [0, 1, 0]}
    courant_limit: 2.5         # a few leading-edge cells near the tip pass 2
    output: {vtk_every: 125}
  interface:
    executable: interface_node
    role: interface
    surface_mesh: wing
    structural_mesh: agard_beam
    method: beam
    elastic_axis: {root: [0.27935, 0.0, 0.0], axis: [0.683941, 0.729537, 0.0]}
    quad_grid: {chordwise: 60, spanwise: 40}
    sides: {upper: upper, lower: lower}
  structure:
    executable: structure_node
    role: structure
    model: beam
    mesh_id: agard_beam
    modes: 30                  # all of them, as the seed
    damping: {modal: 0.5}      # heavy, so that the response settles within the run
    output: {span_every: 12, residual_window: 250}   # static_residual_mean over the last 0.05 s
    beam:                      # scripts/agard_beam: Yates' 9.60 / 38.17 / 48.35 / 91.54 Hz
      length: 1.044498
      elements: 10
      root: [0.279350, 0.0, 0.0]
      axis: [0.683941, 0.729537, 0.0]
      stations: [0, 0.10445, 0.2089, 0.313349, 0.417799, 0.522249, 0.626699, 0.731148, 0.835598, 0.940048, 1.0445]
      EI: [595.913, 518.701, 449.247, 387.013, 331.48, 282.15, 238.542, 200.195, 166.669, 137.542, 112.41]
      GJ: [289.031, 251.582, 217.895, 187.71, 160.775, 136.849, 115.698, 97.0992, 80.8383, 66.7107, 54.5212]
      mass: [2.3642, 2.20573, 2.05275, 1.90527, 1.76328, 1.6268, 1.49581, 1.37031, 1.25032, 1.13582, 1.02682]
      inertia: [0.0216356, 0.0188323, 0.0163107, 0.0140512, 0.0120349, 0.0102439, 0.00866066, 0.00726843, 0.00605121, 0.00499368, 0.00408122]
      offset: [-0.021723, -0.0209823, -0.0202417, -0.019501, -0.0187603, -0.0180196, -0.0172789, -0.0165382, -0.0157975, -0.0150568, -0.0143161]
