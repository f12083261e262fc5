# expect: no_children.yaml:3: sequence: missing 'children'
root:
  sequence:
    memory: true
