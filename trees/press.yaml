doc: >
  A last press, when nothing is left outside but part of the packed object stands above its
  layer (a bend propped up a wall, a loop off the floor): the active arm r, free since its
  release, goes over the box to the most raised place and pushes it down to the layer with
  closed jaws (the paper's Fix, at a point plan_press chooses from the last observation), and
  stays there while the assistant r̄ lets go of its own press and resets (what r̄ held cannot
  spring up past the press), holds on for one relaxation time of a foam that relaxes (let go
  at once, PEF-830's pressed turn in 270x207x80 sprang back 17 mm up), then leaves to z(t0).
root:
  sequence:
    name: press
    children:
      - plan_press
      - movement: {arm: active, gripper: close, primitive: hover, target: press, route: over}
      - movement: {arm: active, gripper: close, primitive: approach, target: press}
      - movement: {arm: active, gripper: close, primitive: fix, target: press, delta_f_m: -0.006}
      - movement: {arm: assistant, gripper: keep, primitive: leave}
      - movement: {arm: assistant, gripper: open, primitive: reset}
      - hold_for_set: {time_constants: 1}
      - movement: {arm: active, gripper: keep, primitive: leave}
