# expect: bad_remap_key.yaml:5: remap: no node here uses key '/activ' (did you mean '/active'?)
root:
  leave:
    arm: active
    remap: {/activ: /left_role}
