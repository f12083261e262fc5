# expect: missing_required.yaml:3: movement: missing required parameter 'primitive'
root:
  movement: {arm: active, gripper: open}
