rounds_done: 2
weights_round: 1
weights: checkpoints/round_1.weights
weights_digest: 62b20b3a50cbff8848ba8c3dd453de27
