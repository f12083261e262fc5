# expect: bad_default.yaml:3: defaults: no node type has a parameter 'delta_hm' (did you mean 'delta_h_m'?)
defaults:
  delta_hm: 0.05
root: success
