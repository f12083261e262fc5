# expect: params_list.yaml:3: leave: parameters must be a mapping
root:
  leave: [left]
