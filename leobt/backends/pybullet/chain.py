"""The LEO as a PyBullet multibody: a chain of rigid segments with explicit bending springs.

Segment i is a capsule (a box for a square section) of length ℓ along its local x. Between two
segments sits a near-massless intermediate link: the parent turns it about y, it turns the next
segment about z, so each joint bends both ways while torsion stays rigid. The springs are
applied every physics step as joint torques τ = −k·θ − c·ω (Bullet's own joint springs are not
stable on a long chain); k, c, the masses and the scaled inertias come from
leobt.backends.sim.rod. The intermediate link gets mass 1e-5 kg and the scaled segment's
smallest principal inertia: with Bullet's default (almost none) a two-gripper fold explodes.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
from scipy.spatial.transform import Rotation

from leobt.backends.pybullet.gripper import Gripper, PinchHold
from leobt.backends.sim.rod import RodDiscretization, centreline_from_segments
from leobt.backends.sim.relaxation import RelaxingRests, StressRelaxation
from leobt.catalog import Shape

INTERMEDIATE_MASS_KG = 1e-5


def _frames_along(nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The base orientation (3x3) and the (n−1, 2) joint angles that lay the chain on ``nodes``.

    A joint's rotation is Ry(a)·Rz(b) in the parent segment's frame; the first segment's y-axis
    is horizontal.
    """
    directions = np.diff(nodes, axis=0)
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    x = directions[0]
    side = np.cross([0.0, 0.0, 1.0], x)
    side = side / np.linalg.norm(side) if np.linalg.norm(side) > 1e-9 else np.array([0.0, 1.0, 0.0])
    frame = np.column_stack([x, side, np.cross(x, side)])
    base = frame.copy()
    angles = np.zeros((len(directions) - 1, 2))
    for i, direction in enumerate(directions[1:]):
        local = frame.T @ direction
        b = math.asin(float(np.clip(local[1], -1.0, 1.0)))
        a = math.atan2(-local[2], local[0])
        angles[i] = (a, b)
        frame = frame @ Rotation.from_euler("yz", [a, b]).as_matrix()
    return base, angles


def _x_axes(quaternions: np.ndarray) -> np.ndarray:
    """The x-axes of (n, 4) [x, y, z, w] quaternions; NaN stays NaN (the guards report it)."""
    x, y, z, w = quaternions.T
    return np.column_stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])


class RodChain:
    """A discrete elastic rod in a PyBullet world: build it, apply its springs, read its state."""

    def __init__(self, client: int, rod: RodDiscretization, nodes: np.ndarray, *, linear_damping: float,
                 angular_damping: float, friction: float, fixed_base: bool = False, color=(0.95, 0.75, 0.2, 1),
                 relaxation: StressRelaxation | None = None, dt: float = 0.0, rolling_friction_m: float = 0.0) -> None:
        """``relaxation`` (with the physics step ``dt`` it is advanced by): the foam's stress
        relaxation in bending; None or a zero fraction keeps the springs resting straight.
        ``rolling_friction_m``: how a round section's segments resist rolling (its flattened
        contact patch, leobt.backends.pybullet.options); a square section's boxes roll on edges."""
        self.client = client
        self.rod = rod
        n, length = rod.segments, rod.segment_length_m
        self.fixed_base = fixed_base
        self._shapes: dict[tuple, tuple[int, int]] = {}
        shapes = [self._segment_shapes(color, k) for k in range(n)]
        inertia = rod.scaled_inertia()
        masses, collisions, visuals, positions, parents, axes, inertial_positions, inertias = [], [], [], [], [], [], [], []
        # createMultiBody derives inertias from the collision shapes; the real ones are set below.
        for i in range(1, n):
            # Intermediate link at the joint, then the segment whose link frame is at its start.
            masses += [INTERMEDIATE_MASS_KG, rod.segment_mass_kg]
            collisions += [-1, shapes[i][0]]
            visuals += [-1, shapes[i][1]]
            positions += [[length / 2 if i == 1 else length, 0.0, 0.0], [0.0, 0.0, 0.0]]
            parents += [2 * i - 2, 2 * i - 1]
            axes += [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
            inertial_positions += [[0.0, 0.0, 0.0], [length / 2, 0.0, 0.0]]
            inertias += [[inertia.smallest] * 3, list(inertia.diagonal)]
        base_rotation, angles = _frames_along(nodes)
        centre = (nodes[0] + nodes[1]) / 2
        self.body = p.createMultiBody(
            baseMass=0.0 if fixed_base else rod.segment_mass_kg,
            baseCollisionShapeIndex=shapes[0][0],
            baseVisualShapeIndex=shapes[0][1],
            basePosition=centre.tolist(),
            baseOrientation=Rotation.from_matrix(base_rotation).as_quat().tolist(),
            linkMasses=masses,
            linkCollisionShapeIndices=collisions,
            linkVisualShapeIndices=visuals,
            linkPositions=positions,
            linkOrientations=[[0.0, 0.0, 0.0, 1.0]] * len(masses),
            linkInertialFramePositions=inertial_positions,
            linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * len(masses),
            linkParentIndices=parents,
            linkJointTypes=[p.JOINT_REVOLUTE] * len(masses),
            linkJointAxis=axes,
            flags=p.URDF_USE_SELF_COLLISION,
            physicsClientId=client,
        )
        self.joints = list(range(2 * (n - 1)))
        self.segment_links = [-1] + [2 * i - 1 for i in range(1, n)]
        for link, link_inertia in zip([-1, *self.joints], [list(inertia.diagonal), *inertias]):
            p.changeDynamics(self.body, link, linearDamping=linear_damping, angularDamping=angular_damping,
                             lateralFriction=friction, jointDamping=0.0, maxJointVelocity=1000.0, physicsClientId=client)
            if rod.leo.section.shape is not Shape.SQUARE and link in self.segment_links:
                p.changeDynamics(self.body, link, rollingFriction=rolling_friction_m, physicsClientId=client)
            if not (fixed_base and link == -1):
                p.changeDynamics(self.body, link, localInertiaDiagonal=link_inertia, physicsClientId=client)
        p.changeDynamics(self.body, -1, activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=client)
        for joint, angle in zip(self.joints, angles.reshape(-1)):
            p.resetJointState(self.body, joint, float(angle), 0.0, physicsClientId=client)
        p.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, forces=[0.0] * len(self.joints),
                                    physicsClientId=client)
        self._exclude_neighbours()
        stiffness = rod.joint_stiffnesses(clamped_first=fixed_base)
        self.stiffness = np.repeat(stiffness, 2)
        self.damping = np.full(len(self.joints), rod.spring_damping_nms)
        active = relaxation is not None and relaxation.active
        self._relaxing = RelaxingRests(relaxation, n - 1, 2) if active else None
        self._dt = dt

    def _segment_shapes(self, color, k: int) -> tuple[int, int]:
        """Collision and visual shapes of segment k in its link frame (which starts at the joint;
        the base's, segment 0's, is at its centre), made once per distinct shape.

        A round segment carries a capsule whose cylinder spans the whole segment, so the chain's
        surface is smooth across joints, shortened near the ends so that no cap reaches past
        the object's end (``RodDiscretization.capsule_axis``). A square section is a box of the
        real size.
        """
        rod, c = self.rod, self.client
        length, radius = rod.segment_length_m, rod.radius_m
        start = -length / 2 if k == 0 else 0.0
        if rod.leo.section.shape is Shape.SQUARE:
            key = ("box", start)
        else:
            near, far = rod.capsule_axis(k)
            key = ("capsule", start, near, far)
        if key in self._shapes:
            return self._shapes[key]
        if rod.leo.section.shape is Shape.SQUARE:
            half = [length / 2, radius, radius]
            offset = [start + length / 2, 0.0, 0.0]
            collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, collisionFramePosition=offset, physicsClientId=c)
            visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, visualFramePosition=offset, rgbaColor=color, physicsClientId=c)
        else:
            along = Rotation.from_euler("y", 90, degrees=True).as_quat().tolist()
            offset = [start + (near + far) / 2, 0.0, 0.0]
            collision = p.createCollisionShape(p.GEOM_CAPSULE, radius=radius, height=far - near, collisionFramePosition=offset,
                                               collisionFrameOrientation=along, physicsClientId=c)
            visual = p.createVisualShape(p.GEOM_CAPSULE, radius=radius, length=far - near, visualFramePosition=offset,
                                         visualFrameOrientation=along, rgbaColor=color, physicsClientId=c)
        self._shapes[key] = (collision, visual)
        return collision, visual

    def _exclude_neighbours(self) -> None:
        """No collisions between segments that touch at rest: those closer along the rod than d_O."""
        n = self.rod.segments
        reach = int(math.ceil(2 * self.rod.radius_m / self.rod.segment_length_m)) + 1
        for i in range(n):
            for j in range(i + 1, min(n, i + reach + 1)):
                p.setCollisionFilterPair(self.body, self.body, self.segment_links[i], self.segment_links[j], 0,
                                         physicsClientId=self.client)

    def hold(self, gripper: Gripper, enclosed: np.ndarray) -> PinchHold:
        """Pinch the enclosed segment nearest the tool (the first of ``enclosed``): fix it to the
        gripper's jaw link, which turns about the jaws' closing axis against the pads' friction."""
        return PinchHold(self.client, gripper.body, self.body, self.segment_links[int(enclosed[0])])

    def apply_springs(self) -> None:
        """Set this step's bending torques on every joint."""
        p.setJointMotorControlArray(self.body, self.joints, p.TORQUE_CONTROL, forces=self.bending_torques().tolist(),
                                    physicsClientId=self.client)

    def bending_torques(self) -> np.ndarray:
        """This step's τ = −k·(θ − θ_rest) − c·ω per joint (θ_rest = 0 unless the foam relaxes:
        then the rest its Maxwell branch has crept to, advanced by one step)."""
        states = p.getJointStates(self.body, self.joints, physicsClientId=self.client)
        angle = np.fromiter((s[0] for s in states), float, len(states))
        rate = np.fromiter((s[1] for s in states), float, len(states))
        if self._relaxing is not None:
            angle = angle - self._relaxing.advance(angle.reshape(-1, 2), self._dt).reshape(-1)
        return -self.stiffness * angle - self.damping * rate

    def segment_states(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Centres (n, 3), unit axes (n, 3), linear (n, 3) and angular (n, 3) velocities of the segments."""
        c = self.client
        base_position, base_orientation = p.getBasePositionAndOrientation(self.body, physicsClientId=c)
        base_linear, base_angular = p.getBaseVelocity(self.body, physicsClientId=c)
        links = p.getLinkStates(self.body, self.segment_links[1:], computeLinkVelocity=1, physicsClientId=c)
        positions = [base_position] + [s[0] for s in links]
        orientations = [base_orientation] + [s[1] for s in links]
        axes = _x_axes(np.array(orientations))
        linear = [base_linear] + [s[6] for s in links]
        angular = [base_angular] + [s[7] for s in links]
        return np.array(positions), axes, np.array(linear), np.array(angular)

    def guard_state(self, period_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The centre line, and the segments' linear and angular velocities, for the guards."""
        centres, axes, linear, angular = self.segment_states()
        return centreline_from_segments(centres, axes, self.rod.segment_length_m), linear, angular

    def centreline(self) -> np.ndarray:
        """(n+1, 3) points of the centre line, from the first end."""
        centres, axes, _, _ = self.segment_states()
        return centreline_from_segments(centres, axes, self.rod.segment_length_m)

    def segment_pose(self, segment: int) -> tuple[tuple, tuple]:
        """World position and orientation of a segment's centre (its inertial frame)."""
        link = self.segment_links[segment]
        if link == -1:
            return p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        state = p.getLinkState(self.body, link, physicsClientId=self.client)
        return state[0], state[1]
