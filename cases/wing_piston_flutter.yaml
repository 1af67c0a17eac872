description: >
  A cantilever bending-torsion beam wing (10 elements, elastic axis at 40 % chord, centre
  of mass 5 cm aft of it) in supersonic flow at Mach 2, first-order piston theory on ten
  strips. Sweep the dynamic pressure with scripts/flutter_sweep (docs/flutter.md).
time:
  dt: 0.0005
  steps: 1600
coupling:
  scheme: implicit
  order: [fluid, structure]
  predictor: linear
  acceleration: {method: iqn-ils, omega: 0.5, reuse: 4}
  convergence:
    fields: [StructuralDisplacement/wing, StructuralLoads/wing]
    relative: 1.0e-9
    max_iterations: 30
run:
  progress: [structure.tip_deflection, structure.tip_twist]
nodes:
  fluid:
    executable: aero_node
    role: fluid
    model: piston-theory
    mach: 2.0
    mesh_id: wing
    points: 11
    density: 0.4
    dynamic_pressure: 60000.0
    semichord: [0.25, 0.2]
    elastic_axis: -0.2
    span: 1.0
  structure:
    executable: structure_node
    role: structure
    model: beam
    mesh_id: wing
    modes: 4
    beam:
      length: 1.0
      elements: 10
      EI: 4000.0
      GJ: 1500.0
      mass: 5.0
      inertia: 0.06
      offset: 0.05
    initial:
      modal_velocity: [0.02, 0.02, 0.02, 0.02]
