# expect: unknown_param.yaml:5: unknown key 'dleta_h_m' (did you mean 'delta_h_m'?)
root:
  hover:
    arm: active
    dleta_h_m: 0.05
    target: grasp
