description: >
  The wing of wing_piston_flutter.yaml through the full chain of the seed's coupled
  procedure: piston theory on the wetted-surface grid (upper and lower patches, the CFD
  side of the contract) -> interface node (the seed's QUAD4 transfer) -> beam structure
  -> interface node (rigid links) -> surface displacements.
time:
  dt: 0.0005
  steps: 1600
coupling:
  scheme: implicit
  order: [interface.displacements, fluid, interface.loads, structure]
  predictor: linear
  acceleration: {method: iqn-ils, omega: 0.5, reuse: 4}
  convergence:
    fields: [StructuralDisplacement/wing_beam, StructuralLoads/wing_beam]
    relative: 1.0e-9
    max_iterations: 30
run:
  progress: [structure.tip_deflection, structure.tip_twist]
nodes:
  fluid:
    executable: aero_node
    role: fluid
    model: piston-surface
    mesh_id: wing
    ni: 31
    nj: 21
    span: 1.0
    root_chord: 0.5
    tip_chord: 0.4
    tip_leading_edge: 0.04     # elastic axis (40 % chord) straight along y at x = 0.2
    thickness: 0.0
    mach: 2.0
    density: 0.4
    dynamic_pressure: 60000.0
  interface:
    executable: interface_node
    role: interface
    surface_mesh: wing
    structural_mesh: wing_beam
    method: beam
    elastic_axis: {root: [0.2, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
    quad_grid: {chordwise: 60, spanwise: 40}
    sides: {upper: upper, lower: lower}
  structure:
    executable: structure_node
    role: structure
    model: beam
    mesh_id: wing_beam
    modes: 4
    beam:
      length: 1.0
      elements: 10
      root: [0.2, 0.0, 0.0]
      EI: 4000.0
      GJ: 1500.0
      mass: 5.0
      inertia: 0.06
      offset: 0.05
    initial:
      modal_velocity: [0.02, 0.02, 0.02, 0.02]
