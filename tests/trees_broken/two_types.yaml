# expect: two_types.yaml:5: a node is one mapping key, its type, but this one has several
root:
  sequence:
    children:
      - leave: {arm: left}
        reset: {arm: left}
