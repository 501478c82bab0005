rounds_done: 0
weights_round: 0
weights: ""
weights_digest: ""
