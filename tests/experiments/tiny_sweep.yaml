# Six small cells: two policies times three seeds zipped with episode counts.
base: tiny.yaml
grid:
  policy: [goal, flocking]
zip:
  seed: [0, 3, 9]
  episodes: [1, 2, 1]
