# expect: missing_root.yaml:2: missing 'root'
doc: a tree without its top node
defaults: {delta_h_m: 0.05}
