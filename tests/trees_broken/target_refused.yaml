# expect: target_refused.yaml:3: primitive 'leave' takes no 'target'
root:
  movement: {arm: active, gripper: close, primitive: leave, target: grasp}
