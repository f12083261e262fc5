# expect: out_of_range.yaml:3: 'attempts' must be integer ≥ 1
root:
  retry: {attempts: 0, child: success}
