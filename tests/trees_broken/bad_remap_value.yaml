# expect: bad_remap_value.yaml:5: remap: 'left role' is not a blackboard key
root:
  leave:
    arm: active
    remap: {/active: left role}
