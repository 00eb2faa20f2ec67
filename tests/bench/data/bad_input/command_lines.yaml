# The bad-input corpus of `python -m bench` (issue 16): each command line, and the one line it must
# print (stderr, exit status 2, before any trial). `{bad_input}` is this folder (its scenario/ holds
# the malformed scenario files). tests/bench/test_bad_input_corpus.py checks every entry in-process,
# and a sample of them through the CLI (marked integration).
# `starts_with` instead of `error`: the rest of the line lists keys or options that grow as the
# project does (a new scenario, a new sim setting); the key and the problem are checked exactly.
- args: dt_s=1e308
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 1e+308'
- args: sim=kinematic dt_s=1e308
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 1e+308'
- args: max_duration_s=1e308
  error: 'error: max_duration_s: must be in (0, 3600] s, got 1e+308'
- args: method.name=mpc
  starts_with: 'error: method.name: is set by the method choice with its settings: write method=mpc'
- args: sim.name=kinematic
  starts_with: 'error: sim.name: is set by the sim choice with its settings: write sim=kinematic'
- args: -m seed=range(0,10,0)
  error: 'error: seed: range(0,10,0): range() arg 3 must not be zero'
- args: -m seed=interval(0,1)
  error: 'error: seed: interval(0,1) is a continuous range; a sweep needs values: a,b,c, range(start, stop[, step]) or glob(pattern) for a config group'
- args: -m seed=glob(*)
  error: 'error: seed: glob() selects options of a config group (method, scenario, ...); seed is not one: give values (a,b,c) or range(...)'
- args: =5
  error: 'error: command line: ''=5'' has no key; write key=value (e.g. seed=5)'
- args: ~gamma
  error: 'error: gamma: is required by the trial and cannot be deleted (~gamma); give a value instead'
- args: gamma=${nope}
  error: 'error: gamma: ${nope} gives: Interpolation key ''nope'' not found'
- args: gamma=${oc.env:HOME}
  error: 'error: gamma: ${oc.env:HOME} gives: must be a number, got ''/root'''
- args: -m hydra/launcher=nonexistent seed=0,1
  error: 'error: hydra/launcher: unknown choice ''nonexistent''; allowed: basic, joblib, submitit_local, submitit_slurm, warm'
- args: -m hydra/launcher=warm hydra.launcher.n_jobs=0 seed=0,1
  error: 'error: hydra.launcher.n_jobs: 0 is not allowed; give a number of workers >= 1, or -1 for one per core'
- args: -m hydra/launcher=warm hydra.launcher.start_method=threads seed=0,1
  error: 'error: hydra.launcher.start_method: ''threads'' is not allowed; one of auto, fork, forkserver, spawn'
- args: --config-dir /nonexistent/lab_conf scenario=my_world
  error: 'error: --config-dir: /nonexistent/lab_conf does not exist; give a folder holding your own config groups (scenario/, robot/, ...)'
- args: -m hydra.sweeper.params.gamma=0.3,1.5
  error: 'error: hydra.sweeper.params.gamma: Hydra''s own settings take one value, not a sweep; sweep it as gamma=0.3,1.5 with -m'
- args: -m experiment=paper method.speed_mps=0.1 seed=0
  starts_with: 'error: method.speed_mps: is not a key of method; allowed: '
- args: sim=kinematic dt_s=1e-9
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 1e-09'
- args: dt_s=10
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 10'
- args: dt_s=5
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 5'
- args: -m seed=0,1 seed=2,3
  error: 'error: seed: is given twice (seed=0,1 then seed=2,3) and one is a sweep; Hydra would keep only the last: give the key once'
- args: hydra.sweep.dir=
  error: 'error: hydra.sweep.dir: is empty: give a folder (outputs would land in the working directory)'
- args: -m method.speed_mps=0.2,0.25 robot.max_linear_mps=0.26,0.22
  error: 'error: method.speed_mps: must be <= robot.max_linear_mps = 0.22, got 0.25 (sweep point: method.speed_mps=0.25 robot.max_linear_mps=0.22)'
- args: dt_s=0.005
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 0.005'
- args: dt_s=0.3
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 0.3'
- args: dt_s=inf
  error: 'error: dt_s: must be a finite number, got inf'
- args: dt_s=nan
  error: 'error: dt_s: must be a finite number, got nan'
- args: dt_s=-1e308
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got -1e+308'
- args: max_duration_s=-5
  error: 'error: max_duration_s: must be in (0, 3600] s, got -5'
- args: max_duration_s=inf
  error: 'error: max_duration_s: must be a finite number, got inf'
- args: dt_s=0.01 max_duration_s=3000
  error: 'error: max_duration_s: 3000 s at dt_s = 0.01 s is 300000 steps; at most 100000 steps per trial (max_duration_s <= 1000 s at this dt_s)'
- args: sim=pybullet dt_s=1e-7
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 1e-07'
- args: max_duration_s=1e400
  error: 'error: max_duration_s: must be a finite number, got inf'
- args: ik.name=slsqp
  starts_with: 'error: ik.name: is set by the ik choice with its settings: write ik=slsqp'
- args: sync.name=none
  starts_with: 'error: sync.name: is set by the sync choice with its settings: write sync=none'
- args: planner.name=prm
  starts_with: 'error: planner.name: is set by the planner choice with its settings: write planner=prm'
- args: -m seed=range(5,0)
  error: 'error: seed: seed=range(5,0) gives no value; the sweep would run nothing'
- args: -m seed=range(0,1,0.0)
  error: 'error: seed: range(0,1,0.0): Invalid range values (start:0, stop:1, step:0)'
- args: -m gamma=interval(0.1,0.5)
  error: 'error: gamma: interval(0.1,0.5) is a continuous range; a sweep needs values: a,b,c, range(start, stop[, step]) or glob(pattern) for a config group'
- args: -m method=glob(q*)
  starts_with: 'error: method: method=glob(q*) matches no option; allowed: '
- args: -m method=glob(p*)
  error: 'error: method: method=glob(p*) also matches png_schema (a type schema, not an option): name the options instead (method=png)'
- args: -m sim=glob(*) seed=0
  error: 'error: sim: sim=glob(*) also matches hardware_schema, kinematic_schema, pybullet_schema (a type schema, not an option): name the options instead (sim=hardware,kinematic,pybullet)'
- args: '='
  error: 'error: command line: ''='' has no key; write key=value (e.g. seed=5)'
- args: ==3
  error: 'error: command line: ''==3'' has no key; write key=value (e.g. seed=5)'
- args: ~dt_s
  error: 'error: dt_s: is required by the trial and cannot be deleted (~dt_s); give a value instead'
- args: ~method.speed_mps
  error: 'error: method.speed_mps: is required by the trial and cannot be deleted (~method.speed_mps); give a value instead'
- args: ~scenario.load_length_m
  error: 'error: scenario.load_length_m: is required by the trial and cannot be deleted (~scenario.load_length_m); give a value instead'
- args: gamma=${oc.env:NO_SUCH_VARIABLE_X}
  error: 'error: gamma: ${oc.env:NO_SUCH_VARIABLE_X} gives: Environment variable ''NO_SUCH_VARIABLE_X'' not found'
- args: dt_s=${gamma}${gamma}
  error: 'error: dt_s: ${gamma}${gamma} gives: must be a number, got ''0.40.4'''
- args: gamma='${seed}'
  error: 'error: gamma: must be in (0.0, 1.0], got 0.0'
- args: -m hydra/sweeper=nonexistent seed=0,1
  error: 'error: hydra/sweeper: unknown choice ''nonexistent''; allowed: basic, optuna'
- args: -m hydra/launcher=joblib,basic seed=0,1
  error: 'error: hydra/launcher: Hydra''s own settings take one value, not a sweep'
- args: --config-dir
  error: 'error: --config-dir: needs a value (a folder or a name)'
- args: --config-dir /etc/hostname scenario=x
  error: 'error: --config-dir: /etc/hostname is not a folder; give a folder holding your own config groups (scenario/, robot/, ...)'
- args: hydra.run.dir=
  error: 'error: hydra.run.dir: is empty: give a folder (outputs would land in the working directory)'
- args: hydra.run.dir='  '
  error: 'error: hydra.run.dir: is empty: give a folder (outputs would land in the working directory)'
- args: -m hydra.sweep.dir=
  error: 'error: hydra.sweep.dir: is empty: give a folder (outputs would land in the working directory)'
- args: -m seed=0,1 seed=5
  error: 'error: seed: is given twice (seed=0,1 then seed=5) and one is a sweep; Hydra would keep only the last: give the key once'
- args: -m seed=1 seed=2,3
  error: 'error: seed: is given twice (seed=1 then seed=2,3) and one is a sweep; Hydra would keep only the last: give the key once'
- args: -m method=png,rrt method=mpc
  error: 'error: method: is given twice (method=png,rrt then method=mpc) and one is a sweep; Hydra would keep only the last: give the key once'
- args: -m gamma=0.3,0.5 +gamma=0.2
  error: 'error: gamma: is given twice (gamma=0.3,0.5 then +gamma=0.2) and one is a sweep; Hydra would keep only the last: give the key once'
- args: -m gamma=0.1,0.2 robot.max_linear_mps=0.26,0.1 method.speed_mps=0.2
  error: 'error: method.speed_mps: must be <= robot.max_linear_mps = 0.1, got 0.2 (sweep point: gamma=0.1 robot.max_linear_mps=0.1)'
- args: -m method=png,rrt dt_s=0.08,0.5
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got 0.5 (sweep point: method=png dt_s=0.5)'
- args: -m method=png,mpc method.speed_mps=0.2
  starts_with: 'error: method.speed_mps: is not a key of method; allowed: '
- args: -m experiment=paper max_duration_s=1e6
  error: 'error: max_duration_s: must be in (0, 3600] s, got 1e+06 (sweep point: method=png seed=0)'
- args: hydra.searchpath=file:///tmp
  error: 'error: hydra.searchpath: must be a list such as [file:///path/to/conf], got ''file:///tmp'''
- args: --config-name nosuch
  error: 'error: --config-name: no primary config ''nosuch'' in the config folders (conf/ and --config-dir); the project''s is ''config'''
- args: --config-dir {bad_input} scenario=heading_word
  error: 'error: scenario.path.start[2]: must be a number, got ''north'''
- args: --config-dir {bad_input} scenario=height_negative
  error: 'error: scenario.height_m: must be a number > 0, got -0.2'
- args: --config-dir {bad_input} scenario=misspelt_key
  starts_with: 'error: scenario.load_lenght_m: is not a key of scenario; allowed: '
- args: --config-dir {bad_input} scenario=misspelt_nested_key
  starts_with: 'error: scenario.path.segments[1].arc.angle: is not a key of arc; allowed: '
- args: --config-dir {bad_input} scenario=no_arc_angle
  error: 'error: scenario.path.segments[1].arc.angle_deg: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=no_arc_radius
  error: 'error: scenario.path.segments[1].arc.radius: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=no_defaults_no_height
  error: 'error: scenario.height_m: is required: the chosen scenario file must set it'
- args: --config-dir {bad_input} scenario=no_formation
  error: 'error: scenario.formation: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=no_height_m
  error: 'error: scenario.height_m: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=no_load_length_m
  error: 'error: scenario.load_length_m: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=no_name
  error: 'error: scenario.name: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=no_waypoint_spacing_m
  error: 'error: scenario.waypoint_spacing_m: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=obstacle_no_height planner=prm
  error: 'error: scenario.obstacles[0].height_m: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=polygon_word planner=prm
  error: 'error: scenario.obstacles[0].polygon[1]: must be [x, y] in [m]'
- args: --config-dir {bad_input} scenario=problem_no_goal planner=prm
  error: 'error: scenario.problem.goal: is required: the chosen scenario file must set it (no default is assumed)'
- args: --config-dir {bad_input} scenario=radius_word
  error: 'error: scenario.path.segments[1].arc.radius: must be a number, got ''large'''
- args: --config-dir {bad_input} scenario=rod_too_short
  error: 'error: scenario.load_length_m: 0.1 m is too short for the two robots: their footprints (planner.robot_radius_m = 0.22 m) overlap at the start; the rod must be longer than 0.44 m'
- args: --config-dir {bad_input} scenario=rod_touching
  error: 'error: scenario.load_length_m: 0.44 m is too short for the two robots: their footprints (planner.robot_radius_m = 0.22 m) overlap at the start; the rod must be longer than 0.44 m'
- args: --config-dir {bad_input} scenario=spacing_just_too_wide
  error: 'error: scenario.waypoint_spacing_m: must be in (0, 0.5] m: the methods follow the reference from waypoint to waypoint, and on an arc of radius R a chord of length s sags s^2/(8R) (0.5 m on R =
    1 m: 31 mm); got 0.51'
- args: --config-dir {bad_input} scenario=spacing_too_wide
  error: 'error: scenario.waypoint_spacing_m: must be in (0, 0.5] m: the methods follow the reference from waypoint to waypoint, and on an arc of radius R a chord of length s sags s^2/(8R) (0.5 m on R =
    1 m: 31 mm); got 5'
- args: --config-dir {bad_input} scenario=tab_indent
  error: 'error: scenario: {bad_input}/scenario/tab_indent.yaml line 7: not valid YAML (found character ''\t'' that cannot start any token)'
- args: --config-dir {bad_input} scenario=top_level_list
  error: 'error: scenario: the chosen scenario file must hold a mapping of keys, not a list'
- args: --config-dir {bad_input} scenario=top_level_scalar
  starts_with: 'error: scenario.just a sentence: is not a key of scenario; allowed: '
- args: --config-dir {bad_input} scenario=waypoint_word
  error: 'error: scenario.waypoints.robot1[1][1]: must be a finite number, got ''here'''
- args: --config-dir {bad_input} scenario=waypoints_not_lists
  error: 'error: scenario.waypoints.robot1: must be a list'
- args: --config-dir {bad_input} scenario=waypoints_unequal
  error: 'error: scenario.waypoints.robot2: must have as many waypoints as robot1 (3), got 2'
- args: --config-dir {bad_input} scenario=yaml_syntax_error
  error: 'error: scenario: {bad_input}/scenario/yaml_syntax_error.yaml line 6: not valid YAML (expected '','' or '']'', but got ''<stream end>'')'
- args: dt_s=-0.08
  error: 'error: dt_s: must be in [0.01, 0.25] s (a control period the IK and the drives can serve; paper: 0.08), got -0.08'
- args: dt_s=abc
  error: 'error: dt_s: must be a number, got ''abc'''
- args: gamma=1.5
  error: 'error: gamma: must be in (0.0, 1.0], got 1.5'
- args: gamma=0
  error: 'error: gamma: must be in (0.0, 1.0], got 0.0'
- args: method=teleport
  starts_with: 'error: method: unknown choice ''teleport''; allowed: '
- args: scenario.load_length_m=-0.65
  error: 'error: scenario.load_length_m: must be a number > 0, got -0.65'
- args: leader=robot3
  error: 'error: leader: must be one of robot1, robot2, auto; got ''robot3'''
- args: leader=auto leader_criterion=nearest
  error: 'error: leader_criterion: must be one of inside, outside, tracking_error; got ''nearest'''
- args: method.navigation_constant=-6
  error: 'error: method.navigation_constant: must be > 0, got -6.0'
- args: robot.joint_velocity_radps=[4,4,4]
  error: 'error: robot.joint_velocity_radps: must be a list of 4 finite numbers, got [4.0, 4.0, 4.0]'
- args: max_duration_s=0
  error: 'error: max_duration_s: must be in (0, 3600] s, got 0'
- args: sim.physics_rate_hz=240
  error: 'error: sim.physics_rate_hz: physics_rate_hz * dt_s must be a whole number of physics steps per control step, got 240 Hz * 0.08 s = 19.2 (e.g. 250 Hz with 0.08 s = 20)'
- args: method=mpc method.horizon=0
  error: 'error: method.horizon: must be an integer >= 1, got 0'
- args: method=rrt method.samples=0
  error: 'error: method.samples: must be an integer >= 1, got 0'
- args: sync=jitter
  starts_with: 'error: sync: unknown choice ''jitter''; allowed: '
- args: ik.max_iterations=abc
  error: 'error: ik.max_iterations: must be a whole number, got ''abc'''
- args: scenario=doorway planner=prm scenario.problem.start=[0.0,0.0,0.0]
  error: 'error: scenario.problem.start: the formation is in collision at the start (clearance_m = 0.05 m): robot2 touches bounds (-0.545 m)'
- args: scenario=doorway planner=none
  starts_with: 'error: planner.name: ''none'' uses a given path, but scenario ''doorway'' is a planning problem; pick one of '
- args: scenario.path.segments.1.arc.radius=-1
  error: 'error: scenario.path.segments[1].arc.radius: must be > 0 [m], got -1.0'
- args: seed=range(3)
  error: 'error: seed: is a sweep (seed=range(3)); run it with -m (--multirun), or give one value'
- args: +bogus=1
  error: 'error: bogus: is not a key of the config (''+'' would add it, but nothing reads it); see `python -m bench --cfg job`'
- args: +sim.rendr=true
  error: 'error: sim.rendr: is not a key of the config (''+'' would add it, but nothing reads it); see `python -m bench --cfg job`'
- args: ++bogus=1
  error: 'error: bogus: is not a key of the config (''+'' would add it, but nothing reads it); see `python -m bench --cfg job`'
- args: scenario=doorway planner=prm scenario.problem.goal=[1.0,1.0,90.0]
  error: 'error: scenario.problem.goal: equals the start: there is nothing to plan'
- args: sim=hardware hardware=emulated +hardware.robots.robot1.devce_id=5
  starts_with: 'error: hardware.robots.robot1.devce_id: unknown key; allowed: '
- args: sim.nosuch=1
  starts_with: 'error: sim.nosuch: is not a key of sim; allowed: '
- args: nosuch=1
  starts_with: 'error: nosuch: is not a top-level key; allowed: '
