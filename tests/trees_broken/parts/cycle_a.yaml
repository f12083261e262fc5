root:
  subtree: {file: cycle_b.yaml}
