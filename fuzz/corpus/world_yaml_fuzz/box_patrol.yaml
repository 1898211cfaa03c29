# A small 5 x 5 m world (bounds +-2.5 m) with the other obstacle kinds: a rotated static box, a
# circle patrolling two waypoints and a circle bouncing between the bounds. Two robots, the second
# seen by the first's sensor (robots_as_obstacles). Keys: docs/world_yaml.md.
physics: {control_dt: 0.1, substeps: 10}
workspace: {half_extent: [2.5, 2.5]}
sensor: {max_rows: 4, range: 3.0, robots_as_obstacles: true}
robots:
  - name: a
    pose: [-2, -2, 0.7853981633974483]   # heading pi/4, towards the centre
  - name: b
    pose: [-2, 2, 0]
    v_max: 0.5          # m/s
    omega_max: 1.0      # rad/s
obstacles:
  - shape: box
    center: [0.5, 0]
    size: [0.6, 0.3]    # m, width along the box's x, height along its y
    yaw: 0.5            # rad
  - shape: circle
    center: [0, 1.5]
    radius: 0.2
    motion: waypoints
    waypoints: [[1.5, 1.5], [1.5, -1.5]]   # patrol (0, 1.5) -> (1.5, 1.5) -> (1.5, -1.5) -> back
    speed: 0.3          # m/s
  - shape: circle
    center: [-1, 0]
    radius: 0.25
    motion: bounce
    velocity: [0.2, -0.1]
