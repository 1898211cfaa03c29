# Our own scenario (not in the thesis): a walled corridor. The leader drives along a 4 m wide
# corridor (|y| < 2 m) that spans the 20 x 20 m workspace, walled by two boxes filling everything
# beyond |y| = 2 m, with three box obstacles staggered inside so that it must weave to reach the
# goal at the origin. Starts are drawn in the 9 m disc as for the leader; the ones within 0.5 m of
# a wall or box are redrawn (start_min_clearance), so every start is inside the corridor.
name: corridor_boxes
description: walled corridor along x with staggered box obstacles (not in the thesis)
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
      - {shape: box, center: [0.0, 6.0], size: [20.0, 8.0]}    # north wall, inner face y = 2
      - {shape: box, center: [0.0, -6.0], size: [20.0, 8.0]}   # south wall, inner face y = -2
      - {shape: box, center: [-6.0, 1.0], size: [1.0, 2.0]}    # blocks the north half
      - {shape: box, center: [-3.0, -1.0], size: [1.0, 2.0]}   # blocks the south half
      - {shape: box, center: [4.0, 0.8], size: [0.8, 1.6], yaw: 0.3}   # tilted, north of centre
  start_radius: 9.0
  start_min_clearance: 0.5
  obstacle_jitter: 0.0       # the walls stay put
encoder: {kind: nearest_rows, rows: 5, scale: 10.0}
evaluation:
  episodes: 4
  seed: 9100
  starts:                    # from both ends of the corridor
    - [-9.0, 0.0, 0.0]
    - [-9.0, 1.2, 0.0]
    - [9.0, 0.0, 3.141592653589793]
    - [9.0, -1.2, 3.141592653589793]
