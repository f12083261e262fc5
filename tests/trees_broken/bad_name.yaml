# expect: bad_name.yaml:5: name 'grasp/hover' must be letters, digits
root:
  sequence:
    children:
      - success: {name: grasp/hover}
