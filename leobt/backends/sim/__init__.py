"""Engine-neutral simulator pieces shared by the PyBullet and MuJoCo backends (numpy only).

The rod discretization, the elastica it is checked against, the depth camera's noise model, the
"what lies between the jaws" test, the guards and the UR3's kinematics: each engine builds its
own scene from these so both simulate the same object, the same camera and the same arms.
"""
