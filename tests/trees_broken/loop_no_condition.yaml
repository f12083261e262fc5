# expect: loop_no_condition.yaml:3: loop_until: missing 'condition'
root:
  loop_until:
    child: success
