# expect: broken_part.yaml:4: unknown node type 'hoover' (did you mean 'hover'?)
root:
  subtree: {file: parts/broken_part.yaml}
