doc: >
  Release the active arm (paper, releasing figure): the assistant r̄, gripper closed, hovers
  above p^F (over the box at z(t0): the object just carried, its tail held up, no longer lies
  where it was seen) and approaches it to hold the object down, then presses it (Fix, 6 mm below the
  centre line: a stiff rod's placed part slid from under the Approach alone, PEF-600 on
  MuJoCo); in the last cycle both hold still for three relaxation times of a foam that relaxes
  (its last turn, let go at once, sprang out of the box: PEF-972 in 270x207x80); then r opens
  and leaves to z(t0). p^F ahead of p^L is first moved with r's jaws
  to where they really hold the object (fix_at_held).
root:
  sequence:
    name: release
    children:
      - fix_at_held
      - movement: {arm: assistant, gripper: close, primitive: hover, target: fix, route: over}
      - movement: {arm: assistant, gripper: close, primitive: approach, target: fix}
      - movement: {arm: assistant, gripper: close, primitive: fix, target: fix, delta_f_m: -0.006}
      - selector:
          name: set-the-end
          children:  # the last cycle: a relaxing foam is held until it takes its set (hold.py)
            - inverter: {child: places_object_end}
            - hold_for_set: {time_constants: 3}
      - movement: {arm: active, gripper: open, primitive: leave}
