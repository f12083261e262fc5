# expect: duplicate_names.yaml:6: duplicate name 'step' among siblings (first at
root:
  sequence:
    children:
      - success: {name: step}
      - failure: {name: step}
