# expect: float_for_int.yaml:5: 'max_cycles' must be integer
root:
  sequence:
    children:
      - next_cycle: {max_cycles: 2.5}
