# A DAgger run of a few seconds for the crash-safety test (kill_test.py): the forest, scaled down
# as in tests/dagger/test_train.cpp (2 s episodes, small frames, a narrow network).
experiment: ../../experiments/forest.yaml
set:
  - sim.t_max=2
  - sensors.gray.width=180
  - sensors.gray.height=90
  - sensors.depth.width=32
  - sensors.depth.height=32
  - student.det_layers=[8, 8]
  - student.det_fc=16
  - student.depth_stem=4
  - student.depth_blocks=[8]
  - student.depth_conv1d=[16, 16]
  - student.depth_fc=16
  - student.imu_layers=[16, 16]
  - student.imu_fc=16
  - student.tcn_channels=16
  - student.head_layers=[16]
  - student.train.batch_chunks=4
  - student.train.chunk_ticks=10
  - student.train.val_fraction=0.2
iterations: 1
initial_episodes: 2
episodes: 1
parallel_episodes: 2
epochs: 3
mix:
  xi: 1.0
