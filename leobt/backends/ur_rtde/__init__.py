"""Real Universal Robots arms through ur_rtde (the ``robot`` extra), with a dry run on a twin.

Nothing here imports ur_rtde or pyrealsense2 until a real robot or camera is connected, so
the package, its dry run and its tests work without the extra.
"""
