scene:
  name: forest
  ground: true
  cylinders:
    - x: 3.5
      y: 7.5
      radius: 1
      height: 12
      material: 1
    - x: 10.5
      y: 7.5
      radius: 1
      height: 12
      material: 1
    - x: 17.5
      y: 7.5
      radius: 1
      height: 12
      material: 1
    - x: 24.5
      y: 7.5
      radius: 1
      height: 12
      material: 1
    - x: 31.5
      y: 7.5
      radius: 1
      height: 12
      material: 1
    - x: 38.5
      y: 7.5
      radius: 1
      height: 12
      material: 1
    - x: 45.5
      y: 7.5
      radius: 1
      height: 12
      material: 1
    - x: 3.5
      y: 17.5
      radius: 1
      height: 12
      material: 1
    - x: 10.5
      y: 17.5
      radius: 1
      height: 12
      material: 1
    - x: 17.5
      y: 17.5
      radius: 1
      height: 12
      material: 1
    - x: 24.5
      y: 17.5
      radius: 1
      height: 12
      material: 1
    - x: 31.5
      y: 17.5
      radius: 1
      height: 12
      material: 1
    - x: 38.5
      y: 17.5
      radius: 1
      height: 12
      material: 1
    - x: 45.5
      y: 17.5
      radius: 1
      height: 12
      material: 1
    - x: 3.5
      y: 27.5
      radius: 1
      height: 12
      material: 1
    - x: 10.5
      y: 27.5
      radius: 1
      height: 12
      material: 1
    - x: 17.5
      y: 27.5
      radius: 1
      height: 12
      material: 1
    - x: 24.5
      y: 27.5
      radius: 1
      height: 12
      material: 1
    - x: 31.5
      y: 27.5
      radius: 1
      height: 12
      material: 1
    - x: 38.5
      y: 27.5
      radius: 1
      height: 12
      material: 1
    - x: 45.5
      y: 27.5
      radius: 1
      height: 12
      material: 1
    - x: 3.5
      y: 37.5
      radius: 1
      height: 12
      material: 1
    - x: 10.5
      y: 37.5
      radius: 1
      height: 12
      material: 1
    - x: 17.5
      y: 37.5
      radius: 1
      height: 12
      material: 1
    - x: 24.5
      y: 37.5
      radius: 1
      height: 12
      material: 1
    - x: 31.5
      y: 37.5
      radius: 1
      height: 12
      material: 1
    - x: 38.5
      y: 37.5
      radius: 1
      height: 12
      material: 1
    - x: 45.5
      y: 37.5
      radius: 1
      height: 12
      material: 1
    - x: 3.5
      y: 47.5
      radius: 1
      height: 12
      material: 1
    - x: 10.5
      y: 47.5
      radius: 1
      height: 12
      material: 1
    - x: 17.5
      y: 47.5
      radius: 1
      height: 12
      material: 1
    - x: 24.5
      y: 47.5
      radius: 1
      height: 12
      material: 1
    - x: 31.5
      y: 47.5
      radius: 1
      height: 12
      material: 1
    - x: 38.5
      y: 47.5
      radius: 1
      height: 12
      material: 1
    - x: 45.5
      y: 47.5
      radius: 1
      height: 12
      material: 1
    - x: 3.5
      y: 57.5
      radius: 1
      height: 12
      material: 1
    - x: 10.5
      y: 57.5
      radius: 1
      height: 12
      material: 1
    - x: 17.5
      y: 57.5
      radius: 1
      height: 12
      material: 1
    - x: 24.5
      y: 57.5
      radius: 1
      height: 12
      material: 1
    - x: 31.5
      y: 57.5
      radius: 1
      height: 12
      material: 1
    - x: 38.5
      y: 57.5
      radius: 1
      height: 12
      material: 1
    - x: 45.5
      y: 57.5
      radius: 1
      height: 12
      material: 1
    - x: 3.5
      y: 67.5
      radius: 1
      height: 12
      material: 1
    - x: 10.5
      y: 67.5
      radius: 1
      height: 12
      material: 1
    - x: 17.5
      y: 67.5
      radius: 1
      height: 12
      material: 1
    - x: 24.5
      y: 67.5
      radius: 1
      height: 12
      material: 1
    - x: 31.5
      y: 67.5
      radius: 1
      height: 12
      material: 1
    - x: 38.5
      y: 67.5
      radius: 1
      height: 12
      material: 1
    - x: 45.5
      y: 67.5
      radius: 1
      height: 12
      material: 1
  boxes:
    []
  random_forest:
    enabled: false
    region_min: [0, 0, 0]
    region_max: [49, 75, 0]
    density: 0.012999999999999999
    radius_min: 0.5
    radius_max: 1
    min_gap: 3
    height: 10
    seed: 1
    keep_clear: []
  starts: [[17, -4, 3], [19, -2, 3], [21, -4, 3], [23, -2, 3], [25, -4, 3]]
  waypoints: [[21, 30, 3], [35, 52, 3], [21, 72, 3], [21, -3, 3]]
  acceptance_radius: 3
  obstacle_metric: true
  albedo: [0.55000000000000004, 0.34999999999999998, 0.59999999999999998, 0.90000000000000002]
seed: 0
episodes: 2
parallel_episodes: 8
policy: goal
trajectories: true
sim:
  dt_control: 0.10000000000000001
  inner_steps: 10
  t_max: 3
  stop_on_crash: true
  start_jitter: 0.20000000000000001
quad:
  mass: 1
  inertia: [0.0082000000000000007, 0.0082000000000000007, 0.0149]
  drag: 0.10000000000000001
  thrust_tau: 0.02
  thrust_max: 30
  torque_max: 1
  r_body: 0.25
  kv: 3
  kv_z: 4
  tilt_max_deg: 35
  k_att: 900
  k_rate: 48
  rtol: 9.9999999999999995e-07
  atol: 1e-08
  method: adams
limits:
  v_max: 3
  a_max: 4
los:
  mu_deg: 0
  sigma_deg: 8
  glance_deg: 0
  glance_period: 2
fov:
  omega_deg: 120
  range: 10
  memory: 0
sensors:
  render: auto
  gray_frame: auto
  gray:
    width: 720
    height: 540
    hfov_deg: 90
    projection: pinhole
  depth:
    width: 224
    height: 224
    hfov_deg: 90
    projection: pinhole
  max_range: 20
  mount: [0.10000000000000001, 0, 0]
  mount_pitch_deg: 0
  sky: 0.80000000000000004
  light: [0.29999999999999999, 0.20000000000000001, 0.93000000000000005]
  ambient: 0.29999999999999999
  max_detections: 8
  min_box_pixels: 4
  isa: auto
  depth_noise: 0
  detection_dropout: 0
  box_jitter: 0
reward:
  w_sep: 0.02
  d_ref: 2.5
  w_mig: 1
  v_ref: 2.0499999999999998
  goal_smoothing: 1
  w_u: 0.10000000000000001
  crash_penalty: 10
  waypoint_bonus: 1
goal:
  v_ref: 2
flocking:
  v_ref: 2
  d_ref: 2.3999999999999999
  k_rep: 3
  k_att: 0.29999999999999999
  k_align: 0.40000000000000002
  k_obs: 3
  obs_range: 2
  lookahead: 0.80000000000000004
  slip: 1
  omnidirectional: true
expert:
  horizon: 20
  dt: 0.10000000000000001
  command_step: 3
  d_ref: 2.5
  w_sep: 0.02
  w_mig: 1
  w_u: 0.10000000000000001
  v_ref: 2.0499999999999998
  goal_smoothing: 1
  v_max: 2.5
  vz_max: 1
  u_max: 2
  z_min: 1
  d_agent_safety: 1.3999999999999999
  d_obs_safety: 1.8
  agent_penalty: 1000
  obstacle_penalty: 100000
  safety_neighbours: range
  separation_neighbours: range
  obstacle_range: 8
  max_neighbours: 6
  max_obstacles: 6
  prune_margin: 0.5
  safety_stride: 2
  ipopt:
    tol: 0.001
    acceptable_tol: 0.01
    acceptable_iter: 5
    constr_viol_tol: 0.0001
    compl_inf_tol: 0.001
    max_iter: 60
    max_cpu_time: 5
    mu_init: 0.00020000000000000001
    bound_push: 9.9999999999999995e-07
    bound_frac: 9.9999999999999995e-07
    mu_strategy: monotone
    warm_start_duals: true
    warm_start_mult_bound_push: 0.01
    retry: true
    mumps_pivot_order: 0
    mumps_mem_percent: 5
    print_level: 0
    min_refinement_steps: 0
  workers: 2
student:
  depth_height: 32
  depth_width: 32
  depth_pool: min
  leaky_slope: 0.01
  det_features: box
  det_layers: [32, 64, 128, 128]
  det_pool: mean
  det_fc: 128
  depth_stem: 16
  depth_blocks: [32, 32]
  depth_conv1d: [128, 64, 64, 64]
  depth_conv1d_kernel: 3
  depth_fc: 128
  imu_layers: [128, 64, 64, 64, 32]
  imu_fc: 128
  tcn_channels: 128
  tcn_kernel: 2
  tcn_dilations: [1, 2, 2, 2, 2]
  dropout: 0.10000000000000001
  head_layers: [128, 64, 64, 64]
  train:
    loss: l1
    lr: 0.001
    lr_schedule: cosine
    lr_min: 1.0000000000000001e-05
    lr_step_gamma: 0.5
    lr_step_epochs: 10
    beta1: 0.90000000000000002
    beta2: 0.999
    eps: 1e-08
    clip_norm: 1
    epochs: 30
    batch_chunks: 16
    chunk_ticks: 32
    task_chunks: 4
    val_fraction: 0.10000000000000001
    patience: 5
    mirror: 0
    seed: 1
