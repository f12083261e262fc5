doc: >
  Grasp the object (paper, "High-Level Behaviors", grasping figure): the active arm r hovers
  above p^G along the object, approaches it with an open gripper, closes and leaves to z(t0).
root:
  sequence:
    name: grasp
    children:
      - movement: {arm: active, gripper: open, primitive: hover, target: grasp}
      - movement: {arm: active, gripper: open, primitive: approach, target: grasp}
      - movement: {arm: active, gripper: close, hold: true, primitive: leave}
