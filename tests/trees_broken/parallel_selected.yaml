# expect: parallel_selected.yaml:3: selected child 'lok' is not a child here (did you mean 'look'?)
root:
  parallel:
    policy: selected
    selected: [lok]
    children:
      - success: {name: look}
      - success: {name: move}
