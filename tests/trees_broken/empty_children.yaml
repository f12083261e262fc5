# expect: empty_children.yaml:4: 'children' must be a non-empty list
root:
  selector:
    children: []
