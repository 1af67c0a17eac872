# The AGARD 445.6 wing of aoa1.yaml at 3 degrees angle of attack (the seed's Figure 5-6).
base: aoa1.yaml
nodes:
  fluid:
    free_stream: {angle_of_attack: 3.0}
