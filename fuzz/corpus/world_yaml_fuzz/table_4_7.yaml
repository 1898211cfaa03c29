# The leader's training layout of the thesis, Table 4.7: a 20 x 20 m workspace (bounds +-10 m)
# with two moving and three static circular obstacles. The envs sample their own start poses; the
# one robot here starts in a free corner so that the file can be replayed as it is
# (`rlnav rollout --world scenarios/worlds/table_4_7.yaml ...`). Keys: docs/world_yaml.md.
physics:
  control_dt: 0.1   # s, 10 Hz (Table 4.2)
  substeps: 10      # Bullet steps of 0.01 s per control step
workspace:
  half_extent: [10, 10]   # m
sensor:
  max_rows: 10
  pad_distance: 10.0      # m
  range: .inf             # m, unlimited
  robots_as_obstacles: false
robots:
  - name: leader
    pose: [-8, 8, 0]      # m, m, rad
obstacles:
  - {shape: circle, center: [-4, 2], radius: 0.75, motion: linear, velocity: [0.5, 0]}
  - {shape: circle, center: [2, -4], radius: 0.5, motion: linear, velocity: [0, 0.25]}
  - {shape: circle, center: [5, 5], radius: 0.35, motion: static}
  - {shape: circle, center: [-4, -2], radius: 0.2, motion: static}
  - {shape: circle, center: [3, -3], radius: 0.8, motion: static}
