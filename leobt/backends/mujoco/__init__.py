"""The MuJoCo backend: the packing cell on MuJoCo 4, rendering its depth camera offscreen.

MuJoCo picks its OpenGL platform when first imported; without a display, EGL (Mesa's llvmpipe
on the CPU) renders offscreen, so it is the default unless MUJOCO_GL is already set. A program
that imported mujoco before leobt, MUJOCO_GL unset, has MuJoCo's default platform (glfw, which
needs a display) whatever is set now, so MUJOCO_GL is then left unset rather than made to claim
a platform MuJoCo does not use.
"""

import os
import sys

MUJOCO_IMPORTED_FIRST = "mujoco" in sys.modules and "MUJOCO_GL" not in os.environ
"""mujoco was imported before leobt without MUJOCO_GL: its platform was chosen already."""

if not MUJOCO_IMPORTED_FIRST:
    os.environ.setdefault("MUJOCO_GL", "egl")
