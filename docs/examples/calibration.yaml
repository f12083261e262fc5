# Calibration of a two-arm packing cell for the ur_rtde backend (see docs/real-robot.md).
# Box frame {F_B}: origin at the box's bottom centre, x along the box's length, z up.
# Lengths in millimetres, angles in degrees; a `matrix` is 4 x 4 in metres.

controller: cb3            # cb3 (RTDE at 125 Hz, the paper's UR3) or e-series (500 Hz)

arms:
  left:                    # works the -x half of the box
    host: 192.168.1.101
    base: {position_mm: [-435, -50, 0], yaw_deg: 0}     # base x-axis towards the box
    home: {position_mm: [-195, 0, 280], yaw_deg: 0}     # x(t0), above the box, out of the camera's way
    gripper: {type: robotiq, speed: 255, force: 50, holding: contact}
  right:                   # works the +x half of the box
    host: 192.168.1.102
    base: {position_mm: [435, -50, 0], yaw_deg: 180}
    home: {position_mm: [195, 0, 280], yaw_deg: 0}
    gripper: {type: robotiq, speed: 255, force: 50, holding: contact}
    # a fixture on a digital output instead:
    # gripper: {type: digital_output, output: 0, close_level: true, actuation_time_s: 0.5}

camera:                    # the top-view RealSense L515
  serial: null             # null: the only RealSense connected
  width: 640
  height: 480
  fps: 30
  pose: {position_mm: [-150, -50, 1100], yaw_deg: 0}    # looking straight down, image x along i_B
  # or the full camera-to-box transform from a hand-eye calibration (OpenCV camera axes):
  # pose: {matrix: [[1, 0, 0, -0.15], [0, -1, 0, -0.05], [0, 0, -1, 1.1], [0, 0, 0, 1]]}

safety:                    # checked before any command is sent
  workspace_mm: {lower: [-580, -450, 0], upper: [580, 450, 500]}
  max_speed_mm_s: 250
  max_acceleration_mm_s2: 1000
  max_angular_speed_deg_s: 85          # within the simulators' 1.5 rad/s, so a dry-run twin accepts the plans
  max_angular_acceleration_deg_s2: 170
  stop_deceleration_mm_s2: 2000
  start_tolerance_mm: 5
  max_tilt_deg: 5
  max_wrist_turn_deg: 360              # θ's turns from home: the gripper's cable; a UR5's wrist 3 stops at ±360°
  max_press_force_n: 30                # a descent (Approach, Fix) stops where the TCP force has changed by this much

motion:
  mode: servo              # servo: servoL every control period; path: one blended moveL
  lookahead_s: 0.1         # servoL lookahead, 0.03 to 0.2 s
  gain: 300                # servoL gain, 100 to 2000
  blend_mm: 5              # moveL blend radius (path mode)
  position_tolerance_mm: 2
  angle_tolerance_deg: 1
  settle_timeout_s: 2
