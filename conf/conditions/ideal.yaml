# The paper's ideal world: the controllers see the backend's pose as it is, every command acts in the
# period it is sent, and the follower has the leader's r̂_L of the same period. Every level is zero,
# so no random number drawn anywhere changes a result: this reproduces results/paper/ exactly.
# Keys, units and ranges: methods/conditions/condition_settings.py (ConditionSettings).
defaults:
  - conditions_schema
  - _self_

name: ideal
scale: 1.0                    # multiplier over every level below (0 = ideal whatever the choice)

# --- localisation (what each robot's controllers see of its base pose)
pose_noise_m: 0.0             # std of the white noise on x and on y of a sample [m]
heading_noise_deg: 0.0        # std of the white noise on the heading of a sample [deg]
pose_bias_m: 0.0              # stationary std of the slowly varying bias on x and y [m] (Gauss-Markov)
heading_bias_deg: 0.0         # stationary std of the heading bias [deg]
bias_time_constant_s: 10.0    # correlation time of the biases [s] (not scaled)
pose_rate_hz: 1000.0          # samples per second (above 1/dt_s = 12.5 Hz: a fresh sample every period)
pose_between_samples: hold    # hold | odometry (the last sample's correction over the backend's pose)

# --- command latency
command_delay_steps: 0        # control periods between computing a command and its action

# --- the leader <-> follower link (methods/conditions/leader_follower_link.py)
link_rate_hz: 1000.0          # messages per second each way (above 12.5 Hz: one every period)
link_delay_s: 0.0             # fixed one-way latency [s]
link_jitter_s: 0.0            # mean of the exponential extra latency [s]
link_loss_rate: 0.0           # long-run fraction of messages lost, in [0, 1]
link_burst_length: 1.0        # mean run of consecutive losses [messages] (Gilbert-Elliott; not scaled)
link_wait_s: 0.02             # how long into a period a robot waits for the other's message [s] (not scaled)
link_timeout_s: 0.25          # a newest message older than this: the follower holds, the leader waits [s]
link_abort_s: 10.0            # a hold longer than this fails the trial [s]; 0 = never (not scaled)
link_outage_start_s: 0.0      # a scheduled total outage of both directions: its start [s] (not scaled)
link_outage_s: 0.0            # and its length [s]; 0 = none (not scaled)

# --- physics (PyBullet only), drawn once per trial from the seed
wheel_friction_spread: 0.0    # relative std of each wheel's friction factor, in [0, 1)
payload_mass_kg: 0.0          # largest extra mass on the rod [kg], drawn uniformly in [0, this]
rod_stiffness_spread: 0.0     # relative std of the rod's axial stiffness factor, in [0, 1)

# --- the rod force where no backend measures it (kinematic world, hardware): a linear spring along the rod,
# force = stiffness * (true length - rod length), tension positive [N]; PyBullet measures its own (its
# sim.rod_axial_stiffness_npm, the same estimate: XM430 servos at their default P gain, two arms in series).
rod_axial_stiffness_npm: 200.0  # axial stiffness of the load path [N/m] (not scaled; rod_stiffness_spread draws around it)
