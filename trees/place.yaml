doc: >
  Place the object in the box (paper, placing figure): the active arm r, holding the object,
  hovers above p^L along the template and approaches it, deforming the object into the box.
  While a tail hangs beyond the jaws the carrying Hover stays Δh = 0.13 m above the template,
  not the 0.08 of the other hovers: the tail droops below the jaws, and a soft PUF-600's,
  carried at 0.08 m in 314x232x80, dragged its end over the +y rim (7.5-7.7 mm into the wall
  on 4 of 10 seeds on MuJoCo; at 0.13 m it passes 39 mm above the rim). The cycle that places
  the object's end carries nothing beyond the jaws and keeps 0.08: lowered from 0.13, a short
  SCF-250 in 314x232x80 on PyBullet came to rest 5 mm off the −y wall and, pressed at its
  first end, swung off the template (e 23-27 mm on 3 of 6 seeds; 0.08 packs all 6).
  An assistant still pressing where p^L is first moves its press to p^F, while the active arm
  holds the object: after a change of roles it fixes the last p^L, and when the end, placed
  there and sprung back out, is placed there again, the carry ended on top of its gripper and
  the Approach came down onto it (PEF-972 in 314x232x80 on PyBullet, seed 0). That happens in
  the cycle that places the end, whose p^F lies behind p^L on the part already laid. Sent
  home instead, the assistant stood in the carry's way when the active arm grasped on its
  side (NL-600 on MuJoCo, seeds 5 and 6).
root:
  sequence:
    name: place
    children:
      - selector:
          name: room-at-place
          memory: true
          children:  # the assistant clear of p^L; else it presses at p^F first, the active arm holding the object
            - assistant_clear_of: {target: place}
            - sequence:
                name: make-room
                children:
                  - movement: {arm: assistant, gripper: close, primitive: leave}
                  - movement: {arm: assistant, gripper: close, primitive: hover, target: fix, route: over}
                  - movement: {arm: assistant, gripper: close, primitive: approach, target: fix}
                  - movement: {arm: assistant, gripper: close, primitive: fix, target: fix, delta_f_m: -0.006}
      - selector:
          name: carry
          memory: true
          children:  # if the cycle places the end, the first branch; else the second (a failed Hover fails both)
            - sequence:
                name: carry-end
                children:
                  - places_object_end
                  - movement: {arm: active, gripper: close, primitive: hover, target: place}
            - sequence:
                name: carry-tail
                children:
                  - inverter: {child: places_object_end}
                  - movement: {arm: active, gripper: close, primitive: hover, target: place, delta_h_m: 0.13}
      - movement: {arm: active, gripper: close, primitive: approach, target: place}
