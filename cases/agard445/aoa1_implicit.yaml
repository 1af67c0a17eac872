# aoa1.yaml with implicit coupling: every step iterated (IQN-ILS) until the beam's
# displacements change by less than 1e-6 relative, at twice the time step (PISO's Courant
# number reaches 2.1 in a few leading-edge cells; the settled state is the same as the
# explicit scheme's at 1e-4 s, docs/agard.md).
base: aoa1.yaml
time:
  dt: 0.0002
  steps: 1500
coupling:
  scheme: implicit
  predictor: linear
  acceleration: {method: iqn-ils, omega: 0.5, reuse: 2}
  convergence:
    fields: [StructuralDisplacement/agard_beam]
    relative: 1.0e-6
    max_iterations: 20
nodes:
  fluid:
    courant_limit: 2.5
    output: {vtk_every: 125}
  structure:
    output: {span_every: 12}
