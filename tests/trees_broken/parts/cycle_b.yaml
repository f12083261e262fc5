# part of include_cycle.yaml
root:
  subtree: {file: cycle_a.yaml}
