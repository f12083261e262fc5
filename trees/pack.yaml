doc: >
  The paper's cyclic action planner (section "State Machine"): observe, choose the active arm
  nearer to P^O, then loop grasp, place, release and (when the other arm is now nearer) change
  the active arm, until no object points are outside the box; the task succeeds when the shape
  difference e has converged to e* = d_O/2. Each cycle ends with the observation that starts the
  next one (the paper measures e at the beginning of every loop), once two frames 0.5 s apart
  agree that the object is at rest (a stiff tail still creeping after the release would be
  grasped where it was seen). A grasp that closes on nothing (a tail still sagging or swinging
  since the look) is tried again, up to three times: the arm goes back out of the camera's view,
  the object is seen again once at rest, and the references are planned anew. When nothing is
  left outside but part of the packed object stands above its layer, the active arm presses it
  down and holds it while the assistant lets go and resets (press.yaml); then both arms go back
  to x(t0) (Reset, "needed to visually observe the object") and a last observation, with nothing
  occluding the box, gives the final e. A press can push part of the object out of the box again
  (PUF-972 in 270x207x80: its tail, left standing against the −x wall by cycle 3 where nothing
  is outside, is levered 45 mm out over the rim by the first press, at the +x end): the presses
  stop, and another round of cycles lays it, the arm nearer to it taking the active role (both
  are free, so no handover), up to three rounds. Part of the object may stand up only once the
  assistant's press is lifted (PEF-600 in 270x207x80: a straight tail against the +x wall bows
  up 49 mm): while the look finds it raised more than 2 mm, the active arm presses and looks
  again, up to three times, and the last look gives the final e; when that look sees part of
  the object outside (PEF-700 in 300x220x80: its end sprang out over the rim once both arms
  had left), another round lays it. An end springing back as its jaws open lifts the outer
  turns 5-8 mm, wedged between the wall and the next turn, and each lifted millimetre adds to e
  (PEF-972 in 270x207x80: e 23.5 mm after one press, 19.7 after three).
defaults:
  delta_h_m: 0.08     # Δh, Hover's height above a reference
  delta_f_m: 0.012    # Δf, Fix's height above the centre line z* (a PEF-38 rod's top is at 0.019)
root:
  sequence:
    name: pack
    children:
      - build_template: {points: 150}
      - retry:
          name: first-look
          attempts: 3
          child: observe
      - loop_until:
          name: rounds
          max_iterations: 3  # a press can push part of the object out again: more cycles lay it
          condition: nothing_outside_box
          child:
            sequence:
              name: round
              children:
                - choose_active_arm
                - selector:
                    name: roles
                    children:  # both arms are free here: the roles change without a handover
                      - active_is_nearest
                      - swap_roles
                - loop_until:
                    name: cycles
                    condition: nothing_outside_box
                    child:
                      sequence:
                        name: cycle
                        children:
                          - next_cycle: {max_cycles: 6}
                          - recover:
                              name: grasp-tries
                              attempts: 3
                              children:
                                - sequence:
                                    name: plan-and-grasp
                                    children:
                                      - plan_references: {placing_offset_m: 0.05, fixing_distance_m: 0.10, clear_packed_turns: true, overbend_end: true}
                                      - subtree: {file: grasp.yaml}
                                - sequence:
                                    name: look-again
                                    children:  # a missed grasp: out of the camera's view, and see where the object is now
                                      - movement: {arm: active, gripper: open, primitive: reset}
                                      - retry:
                                          name: look-before-regrasp
                                          attempts: 16
                                          child:
                                            sequence:
                                              name: still-before-regrasp
                                              children:
                                                - object_at_rest: {interval_s: 0.5, tolerance_m: 0.003}
                                                - observe: {history: replace}
                          - subtree: {file: place.yaml}
                          - subtree: {file: release.yaml}
                          - retry:
                              name: look
                              attempts: 16
                              child:
                                sequence:
                                  name: still-look
                                  children:
                                    - object_at_rest: {interval_s: 0.5, tolerance_m: 0.003}
                                    - observe
                          - choose_active_arm
                          - selector:
                              name: change-if-needed
                              memory: true  # once changing, finish it: after swap_roles the active arm is the nearest
                              children:
                                - active_is_nearest
                                - subtree: {file: change.yaml}
                - selector:
                    name: flatten-if-needed
                    memory: true
                    children:  # up to 3 presses; then, flat or not, the final look's e decides
                      - loop_until:
                          name: flatten
                          max_iterations: 3  # a press can raise another place (a stiff end springs up as a bend goes down)
                          condition:
                            selector:
                              name: flat-or-out
                              children:  # flat; or part of it pushed out of the box: a cycle lays it
                                - object_lies_flat: {tolerance_m: 0.012}
                                - inverter: {child: nothing_outside_box}
                          child:
                            sequence:
                              name: press-and-look
                              children:
                                - subtree: {file: press.yaml}
                                - retry:
                                    name: look-after-press
                                    attempts: 8
                                    child:
                                      sequence:
                                        name: still-after-press
                                        children:
                                          - object_at_rest: {interval_s: 0.5, tolerance_m: 0.003}
                                          - observe: {history: replace}
                      - success
                - selector:
                    name: finish-if-inside
                    memory: true
                    children:  # part of the object pushed out by a press: the next round lays it at once
                      - inverter: {child: nothing_outside_box}
                      - sequence:
                          name: finish
                          children:  # out of the camera's view, a last look, and presses while it stands up
                            - sequence:
                                name: clear-view
                                children:
                                  - movement: {arm: active, gripper: keep, primitive: reset}
                                  - movement: {arm: assistant, gripper: keep, primitive: leave}
                                  - movement: {arm: assistant, gripper: open, primitive: reset}
                            - retry:
                                name: final-look
                                attempts: 3
                                child: observe
                            - selector:
                                name: flat-when-free
                                memory: true
                                children:  # more presses if the object stands up once nothing holds it
                                  - loop_until:
                                      name: flat-free-loop
                                      max_iterations: 3
                                      condition:
                                        selector:
                                          name: flat-or-out-when-free
                                          children:  # flat; or part of it outside once nothing holds it: another round lays it
                                            - object_lies_flat: {tolerance_m: 0.002}
                                            - inverter: {child: nothing_outside_box}
                                      child:
                                        sequence:
                                          name: press-when-free
                                          children:
                                            - subtree: {file: press.yaml}
                                            - movement: {arm: active, gripper: keep, primitive: reset}
                                            - retry:
                                                name: look-when-free
                                                attempts: 8
                                                child:
                                                  sequence:
                                                    name: still-when-free
                                                    children:
                                                      - object_at_rest: {interval_s: 0.5, tolerance_m: 0.003}
                                                      - observe: {history: replace}
                                  - success
      - e_converged: {tolerance: 0.25}
