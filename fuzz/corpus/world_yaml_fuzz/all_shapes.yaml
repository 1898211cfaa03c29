physics: {control_dt: 0.05, substeps: 5}
workspace: {half_extent: [3, 4]}
sensor: {max_rows: 4, pad_distance: 5.0, range: 3.0, robots_as_obstacles: true}
robots:
  - {name: a, pose: [-2, -2, 0.5], radius: 0.12}
  - {name: b, pose: [2, 2, -1.5]}
obstacles:
  - {shape: circle, center: [0, 0], radius: 0.3, motion: static}
  - {shape: box, center: [1, -1], size: [0.4, 0.2], yaw: 0.3, motion: linear, velocity: [0.1, 0]}
  - {shape: circle, center: [-1, 1], radius: 0.2, motion: linear, velocity: [0, -0.2]}
