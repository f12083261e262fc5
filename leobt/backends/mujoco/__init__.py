"""The MuJoCo backend: the packing cell on MuJoCo 4, rendering its depth camera offscreen.

MuJoCo picks its OpenGL platform when first imported; without a display, EGL (Mesa's llvmpipe
on the CPU) renders offscreen, so it is the default unless MUJOCO_GL is already set.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
