"""The LEO as PyBullet's deformable body: a tetrahedral mesh with Bullet's stable neo-Hookean model.

The mesh comes from leobt.backends.sim.tetmesh. Bullet implements the *stable* neo-Hookean
energy, so for Young's modulus E and Poisson's ratio ν it is given NeoHookeanMu = 4/3·μ and
NeoHookeanLambda = λ + 5/6·μ (μ, λ the Lamé parameters); μ and λ as they are give ~0.73·E.
Its elastic forces are explicit and its damping implicit: the body is stable only when
NeoHookeanDamping > dt/2, so the damping is 2·dt. A soft body never collides with a plane,
so the table is a box; it falls asleep below 0.04 m/s unless told not to.

Grasps anchor the mesh nodes between the jaws to a static body that is moved to the
gripper's commanded pose every step: anchors to a dynamic body (the gripper itself) were
unstable even at dt 1/1000.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pybullet as p

from leobt.backends.pybullet.gripper import Gripper, tool_orientation
from leobt.backends.sim.tetmesh import TetMesh, rod_tet_mesh
from leobt.catalog import LEO


def neo_hookean_parameters(youngs_modulus_pa: float, poisson: float) -> tuple[float, float]:
    """(NeoHookeanMu, NeoHookeanLambda) that give E and ν under Bullet's stable neo-Hookean model."""
    mu = youngs_modulus_pa / (2 * (1 + poisson))
    lam = youngs_modulus_pa * poisson / ((1 + poisson) * (1 - 2 * poisson))
    return 4.0 / 3.0 * mu, lam + 5.0 / 6.0 * mu


def write_vtk(mesh: TetMesh, path: Path) -> None:
    """The mesh as a legacy-VTK unstructured grid of tetrahedra (what loadSoftBody reads)."""
    lines = ["# vtk DataFile Version 2.0", "leobt rod", "ASCII", "DATASET UNSTRUCTURED_GRID",
             f"POINTS {len(mesh.nodes)} double"]
    lines += [f"{x:.9f} {y:.9f} {z:.9f}" for x, y, z in mesh.nodes]
    lines.append(f"CELLS {len(mesh.tets)} {5 * len(mesh.tets)}")
    lines += [f"4 {a} {b} {c} {d}" for a, b, c, d in mesh.tets]
    lines.append(f"CELL_TYPES {len(mesh.tets)}")
    lines += ["10"] * len(mesh.tets)
    path.write_text("\n".join(lines) + "\n", encoding="ascii")


class AnchorHold:
    """A soft-body grasp: the enclosed nodes anchored to a static body moved with the gripper."""

    def __init__(self, client: int, body: int, nodes: np.ndarray, pose: np.ndarray) -> None:
        self.client = client
        self.carrier = p.createMultiBody(0.0, -1, -1, basePosition=pose[:3].tolist(),
                                         baseOrientation=tool_orientation(float(pose[3])), physicsClientId=client)
        positions = p.getMeshData(body, -1, flags=p.MESH_DATA_SIMULATION_MESH, physicsClientId=client)[1]
        inverse = p.invertTransform(pose[:3].tolist(), tool_orientation(float(pose[3])))
        self.anchors = []
        for node in nodes:
            local, _ = p.multiplyTransforms(*inverse, positions[int(node)], [0, 0, 0, 1])
            self.anchors.append(p.createSoftBodyAnchor(body, int(node), self.carrier, -1, local, physicsClientId=client))

    def follow(self, pose: np.ndarray) -> None:
        p.resetBasePositionAndOrientation(self.carrier, pose[:3].tolist(), tool_orientation(float(pose[3])),
                                          physicsClientId=self.client)

    def loosen(self, fraction_left: float) -> None:
        """Anchors cannot be weakened: they hold until removed."""

    def remove(self) -> None:
        for anchor in self.anchors:
            p.removeConstraint(anchor, physicsClientId=self.client)
        p.removeBody(self.carrier, physicsClientId=self.client)


class SoftRod:
    """A deformable LEO in a PyBullet deformable world: build it, read its state, grasp it."""

    def __init__(self, client: int, leo: LEO, centreline: np.ndarray, *, cells_across: int, dt: float,
                 friction: float, color=(0.95, 0.85, 0.6, 1)) -> None:
        self.client, self.leo = client, leo
        self.mesh = rod_tet_mesh(leo, centreline, cells_across)
        mu, lam = neo_hookean_parameters(leo.material.youngs_modulus_pa, leo.material.poisson)
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "rod.vtk"
            write_vtk(self.mesh, path)
            self.body = p.loadSoftBody(
                str(path), mass=leo.mass_kg, useNeoHookean=1, NeoHookeanMu=mu, NeoHookeanLambda=lam,
                NeoHookeanDamping=2 * dt, useSelfCollision=1, frictionCoeff=friction, collisionMargin=0.001,
                useFaceContact=1, physicsClientId=client,
            )
        p.changeVisualShape(self.body, -1, rgbaColor=color, flags=p.VISUAL_SHAPE_DOUBLE_SIDED, physicsClientId=client)
        p.changeDynamics(self.body, -1, activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=client)
        self._previous = self.centreline()

    def node_positions(self) -> np.ndarray:
        return np.array(p.getMeshData(self.body, -1, flags=p.MESH_DATA_SIMULATION_MESH, physicsClientId=self.client)[1])

    def centreline(self) -> np.ndarray:
        """(layers, 3) the mean of each cross-section's nodes, from the first end."""
        return self.mesh.centreline(self.node_positions())

    def apply_springs(self) -> None:
        """Nothing to add: Bullet's neo-Hookean forces are the elasticity."""

    def guard_state(self, period_s: float) -> tuple[np.ndarray, np.ndarray, None]:
        """The centre line, its velocities over the last period (finite differences), no spin."""
        line = self.centreline()
        velocities = (line - self._previous) / period_s
        self._previous = line
        return line, velocities, None

    def hold(self, gripper: Gripper, enclosed: np.ndarray) -> AnchorHold:
        """Anchor the mesh nodes that lie between the jaws (all of them, at least the layers found)."""
        pose = gripper.pose()
        nodes = np.flatnonzero(gripper.geometry.jaws.contains(pose, self.node_positions()))
        if nodes.size == 0:
            nodes = np.flatnonzero(np.isin(self.mesh.layer, enclosed))
        return AnchorHold(self.client, self.body, nodes, pose.as_array())
