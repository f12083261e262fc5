doc: >
  Change the active arm (paper, changing-hand figure), run only when the other arm is nearer
  to what is left outside: r fixes the object at p^L, r̄ leaves and resets to x(t0), and the
  roles swap, so r̄ grasps in the next cycle.
root:
  sequence:
    name: change
    children:
      - movement: {arm: active, gripper: close, primitive: fix, target: place}
      - movement: {arm: assistant, gripper: close, primitive: leave}
      - movement: {arm: assistant, gripper: open, primitive: reset}
      - swap_roles
