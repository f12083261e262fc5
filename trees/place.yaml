doc: >
  Place the object in the box (paper, placing figure): the active arm r, holding the object,
  hovers above p^L along the template and approaches it, deforming the object into the box.
  The carrying Hover stays Δh = 0.13 m above the template, not the 0.08 of the empty arms'
  hovers: the tail beyond the jaws droops below them, and a soft PUF-600's, carried at
  0.08 m towards p^L in 314x232x80, dragged its end over the +y rim (7.5-7.7 mm into the
  wall on 4 of 10 seeds; seed 2's centre line came 7 mm below the rim's top, and at 0.13 m
  passes 39 mm above it).
root:
  sequence:
    name: place
    children:
      - movement: {arm: active, gripper: close, primitive: hover, target: place, delta_h_m: 0.13}
      - movement: {arm: active, gripper: close, primitive: approach, target: place}
