rounds_done: 1
weights_round: 1
weights: checkpoints/round_1.weights
weights_digest: 00000000000000000000000000000000
