# Field-of-view study (issue 24, beyond the paper): the forward-camera experiments with the gray
# camera's horizontal FOV at 90, 120, 180 and 360 deg, N_i(t)'s sector omega set to the same width
# (a drone the camera can see is a neighbour and back). 90 and 120 are 720x540 pinhole cameras;
# 180 and 360 are equirectangular at 0.5 deg per pixel (the front hemisphere, the full sphere).
# d_g and phi_order average over N_i(t), so they are measured over each column's own sector.
#   swarmsim sweep experiments/fov_study.yaml --out runs/fov_study
#   /usr/bin/python3 experiments/plot.py runs/fov_study --against fov.omega_deg   # figures/fov_study.png
# The students' cells are `swarmsim eval` runs per FOV with their own weights, into folders that
# the same plot.py call takes beside runs/fov_study (experiments/results/forward_cameras.md).
name: fov_study
set:
  seed: 0
  episodes: 20
  policy: expert
grid:
  base: [street_forward.yaml, forest_forward.yaml]
zip:
  fov.omega_deg:             [90, 120, 180, 360]
  sensors.gray.hfov_deg:     [90, 120, 180, 360]
  sensors.gray.projection:   [pinhole, pinhole, equirectangular, equirectangular]
  sensors.gray.width:        [720, 720, 360, 720]
  sensors.gray.height:       [540, 540, 360, 360]
