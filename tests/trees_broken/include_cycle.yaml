# expect: cycle_b.yaml:3: subtree include cycle: cycle_a.yaml → cycle_b.yaml → cycle_a.yaml
root:
  subtree: {file: parts/cycle_a.yaml}
