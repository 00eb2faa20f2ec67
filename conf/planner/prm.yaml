# PRM (the paper's planner): roadmap of forward, curvature-bounded SE(2) motions of the load
# centre, each milestone joined to its `neighbours` nearest milestones; shortest path by Dijkstra.
defaults:
  - planner_schema
  - _self_

name: prm
time_limit_s: 2.0            # wall-clock budget of the search for a first path [s] (PRM: its improvement is bounded by size)
neighbours: 30               # c nearest neighbours tried per milestone (OMPL default 10)
max_roadmap_vertices: 3000   # fail when the roadmap reaches this size without a path
clearance_m: 0.05            # kept between the footprint and obstacles / bounds [m]
footprint: disc              # disc | box
robot_radius_m: 0.22         # TurtleBot3 Waffle Pi [m]
robot_length_m: 0.281        # box footprint along the heading [m]
robot_width_m: 0.306         # box footprint across the heading [m]
footprint_offset_m: 0.0      # footprint centre behind the end effector [m]
motion_check_step_m: 0.06    # largest footprint travel between two checked poses [m]
wall_aligned_fraction: 0.5   # share of samples heading along the nearest wall (rest uniform)
improve_fraction: 1.0        # after the first solution grow the roadmap by this share more, query again (0.25: half the search time, paths up to ~40 % longer on some seeds)
simplify: true               # shortcut and smooth the path (forward motions only)
min_turn_radius_m: 0.3       # neither end-effector path turns tighter than this [m]
