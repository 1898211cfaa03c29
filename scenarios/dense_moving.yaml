# Our own scenario (not in the thesis): a dense field of 12 moving obstacles of all three motion
# laws (four bouncing between the bounds, four patrolling waypoints, four linear) plus two static
# ones, in the leader's 20 x 20 m workspace. More obstacles than the sensor's 10 rows, so the
# encoder sees only the 10 nearest (SPEC §4).
name: dense_moving
description: 14 obstacles, 12 moving (bounce, waypoints, linear), more than the 10 sensor rows
env: leader
config:
  world:
    workspace: {half_extent: [10, 10]}
    robots:
      - name: leader
        pose: [0, 0, 0]
        v_max: 2.0       # m/s, motor saturation on every robot (SPEC §2; missing here until Dec 24)
        omega_max: 4.0   # rad/s
    obstacles:
      - {center: [-6.0, 6.0], radius: 0.5, motion: bounce, velocity: [0.4, -0.3]}
      - {center: [6.0, 6.0], radius: 0.4, motion: bounce, velocity: [-0.3, -0.4]}
      - {center: [6.0, -6.0], radius: 0.6, motion: bounce, velocity: [-0.5, 0.2]}
      - {center: [-6.0, -6.0], radius: 0.3, motion: bounce, velocity: [0.2, 0.5]}
      - {center: [-3.0, 0.0], radius: 0.4, motion: waypoints, waypoints: [[-3.0, 4.0]], speed: 0.3}
      - {center: [3.0, 0.0], radius: 0.4, motion: waypoints, waypoints: [[3.0, -4.0]], speed: 0.3}
      - {center: [0.0, 3.0], radius: 0.35, motion: waypoints, waypoints: [[4.0, 3.0], [4.0, 6.0]], speed: 0.4}
      - {center: [0.0, -3.0], radius: 0.35, motion: waypoints, waypoints: [[-4.0, -3.0], [-4.0, -6.0]], speed: 0.4}
      - {center: [-8.0, 2.0], radius: 0.5, motion: linear, velocity: [0.3, 0.0]}
      - {center: [8.0, -2.0], radius: 0.5, motion: linear, velocity: [-0.3, 0.0]}
      - {center: [2.0, 8.0], radius: 0.45, motion: linear, velocity: [0.0, -0.25]}
      - {center: [-2.0, -8.0], radius: 0.45, motion: linear, velocity: [0.0, 0.25]}
      - {center: [5.0, 2.5], radius: 0.7}
      - {center: [-5.0, -2.5], radius: 0.7}
  obstacle_jitter: 0.5
encoder: {kind: nearest_rows, rows: 5, scale: 10.0}
evaluation: {episodes: 10, seed: 9200}
