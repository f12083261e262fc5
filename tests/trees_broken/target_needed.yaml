# expect: target_needed.yaml:3: primitive 'hover' needs a 'target'
root:
  movement: {arm: active, gripper: open, primitive: hover}
