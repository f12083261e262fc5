# The cell of docs/bench/mujoco-finger-round.md: the default cell, with the fingers meeting the
# rod's round capsules (docs/mujoco.md, round 12). object and box are replaced by each run's.
object: PEF-972
box: 270x207x80
mujoco:
  finger_contact: round
