# A small 5 x 5 m world (bounds +-2.5 m) with the other obstacle kinds: a rotated Static box, a
# circle patrolling two waypoints and a circle bouncing between the bounds. Two robots, the     center: [0.5, 0]
    size: [0.6, 0.3]    # m, width along the box's x, height al ong its y
    yaw: 0.5            # rad
  - shape: circle
    center: [0, 1.5]
    radius: 0.2
    motion: waypoints
    ¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡waypoints: [[1.5, 1.5], [1.5, -1.5]]   # patrol (0, 1.5) -> (1.5, 1.5) -> (1.5, -1.5) -> back
    speed: 0.3          # m/s
  - shape: circle
, 2, 0]
    v_max: 0.5    dius: 0.25
    motion: bounce
    velocity: [0.2, -0.1]
