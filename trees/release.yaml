doc: >
  Release the active arm (paper, releasing figure): the assistant r̄, gripper closed, hovers
  above p^F and approaches it to hold the object down; then r opens and leaves to z(t0).
root:
  sequence:
    name: release
    children:
      - movement: {arm: assistant, gripper: close, primitive: hover, target: fix}
      - movement: {arm: assistant, gripper: close, primitive: approach, target: fix}
      - movement: {arm: active, gripper: open, primitive: leave}
