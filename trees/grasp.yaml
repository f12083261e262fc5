doc: >
  Grasp the object (paper, "High-Level Behaviors", grasping figure): the active arm r hovers
  above p^G along the object, approaches it with an open gripper, closes and leaves to z(t0).
  A grasp above the box's rim (on a stiff tail propped on it) is not lifted: lifting it would
  lever the packed part out of the box.
root:
  sequence:
    name: grasp
    children:
      - movement: {arm: active, gripper: open, primitive: hover, target: grasp}
      - movement: {arm: active, gripper: open, primitive: approach, target: grasp, depth_m: 0.015}
      - movement: {arm: active, gripper: close, hold: true, primitive: leave, rise: below_rim}
