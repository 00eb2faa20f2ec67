# RRT-sampling base tracking (paper Sec. IV-B, eqs. 14-16): per period and robot, draw `samples`
# random (v, omega) within the ranges, drive each for dt along the exact arc, keep the best.
# Seeded from the trial's seed (one stream per robot). Stop-and-Sync and leader-follower IK run on top.
defaults:
  - rrt_schema
  - _self_

name: rrt
samples: 500                                   # random (v, omega) pairs per period (>= 1)
v_min_mps: 0.0                                 # sampled linear velocity range [m/s]
v_max_mps: ${robot.max_linear_mps}
omega_max_radps: ${robot.max_angular_radps}    # sampled angular velocity in [-omega_max, omega_max] [rad/s]
# reach_circle: J = |d - rho_d| (eq. 14, as printed); nearest: J = d (the paper's prose). Eq. 14 can
# hover just outside the reach circle for many periods (see methods/base_tracking/rrt_sampling.py).
objective: reach_circle
