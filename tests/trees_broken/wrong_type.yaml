# expect: wrong_type.yaml:6: 'delta_h_m' must be number > 0 ≤ 0.5 (m), got 'high'
root:
  hover:
    arm: active
    target: grasp
    delta_h_m: high
