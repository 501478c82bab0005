name: random
starts: [[0, -5, 1], [2, -5, 1]]
waypoints: [[0, 5, 1], [0, -5, 1]]
random_forest: {enabled: true, region_min: [-10, -3], region_max: [10, 3], density: 0.05, radius_min: 0.2, radius_max: 0.5, seed: 3}
boxes: [{min: [3, 3, 0], max: [4, 4, 2]}]
