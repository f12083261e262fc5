doc: >
  Place the object in the box (paper, placing figure): the active arm r, holding the object,
  hovers above p^L along the template and approaches it, deforming the object into the box.
root:
  sequence:
    name: place
    children:
      - movement: {arm: active, gripper: close, primitive: hover, target: place}
      - movement: {arm: active, gripper: close, primitive: approach, target: place}
