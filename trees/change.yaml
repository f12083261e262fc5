doc: >
  Change the active arm (paper, changing-hand figure), run only when the other arm is nearer
  to what is left outside: r fixes the object at p^L, r̄ leaves and resets to x(t0), and the
  roles swap, so r̄ grasps in the next cycle. Lifting r̄'s press moves what it held (a stiff
  tail propped on the rim sinks by centimetres: PEF-972 after cycle 2), so the object is seen
  again, once at rest, and that look replaces the cycle's last one.
root:
  sequence:
    name: change
    children:
      - movement: {arm: active, gripper: close, primitive: fix, target: place}
      - movement: {arm: assistant, gripper: close, primitive: leave}
      - movement: {arm: assistant, gripper: open, primitive: reset}
      - swap_roles
      - retry:
          name: look-again
          attempts: 16
          child:
            sequence:
              name: still-look-again
              children:
                - object_at_rest: {interval_s: 0.5, tolerance_m: 0.003}
                - observe: {history: replace}
