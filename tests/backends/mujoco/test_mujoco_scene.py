"""The generated MJCF: the rod's mass and springs, the cell's walls, the camera, the cantilever."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from leobt.backends.base import Backend, Capability
from leobt.backends.mujoco.backend import MuJoCoBackend
from leobt.backends.mujoco.cantilever import cantilever
from leobt.backends.mujoco.camera import DepthCamera, check_offscreen_rendering
from leobt.backends.mujoco.mjcf import rod_body
from leobt.backends.registry import BackendError, backend_capabilities, create_backend
from leobt.backends.sim.elastica import elastica_droop_m
from leobt.catalog import MATERIALS, parse_box, parse_object
from leobt.perception.pipeline import perceive
from leobt.scenario import CameraSpec, Scenario

from mujoco_scenes import ROD_FIRST_END_X_M, ROD_Y_M, short_scenario


def test_the_registry_builds_it_and_it_satisfies_the_protocol(backend):
    assert backend_capabilities("mujoco") == frozenset(Capability)
    assert isinstance(backend, Backend)
    other = create_backend("mujoco", short_scenario())
    assert other.name == "mujoco" and other.time() == 0.0
    other.close()
    other.close()


def test_a_machine_that_cannot_render_offscreen_is_told_the_fix_before_anything_moves(monkeypatch):
    def no_gl(*args, **kwargs):  # what MuJoCo raises where no OpenGL platform loads (MUJOCO_GL=glx, no display)
        raise mujoco.FatalError("an OpenGL platform library has not been loaded into this process")

    monkeypatch.setattr(mujoco, "Renderer", no_gl)
    check_offscreen_rendering.cache_clear()
    try:
        with pytest.raises(BackendError, match=r"cannot render .* apt-get install libegl1 .* --backend pybullet"):
            MuJoCoBackend(short_scenario())
    finally:
        check_offscreen_rendering.cache_clear()


def test_a_program_that_imported_mujoco_first_is_told_the_import_order_is_why_it_cannot_render():
    # MuJoCo fixes its GL platform at import: imported before leobt with MUJOCO_GL unset and no
    # display, it has glfw, and setting MUJOCO_GL afterwards would only make the error lie.
    program = (
        "import os, mujoco\n"
        "from leobt.backends.mujoco.camera import check_offscreen_rendering\n"
        "assert 'MUJOCO_GL' not in os.environ\n"
        "check_offscreen_rendering()\n"
    )
    environment = {name: value for name, value in os.environ.items() if name not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    run = subprocess.run([sys.executable, "-c", program], env=environment, capture_output=True, text=True, timeout=120)
    assert run.returncode != 0
    last_line = run.stderr.strip().splitlines()[-1]
    assert last_line.startswith("leobt.backends.registry.BackendError: MuJoCo cannot render")
    assert "MUJOCO_GL unset" in last_line and "set MUJOCO_GL=egl before importing mujoco" in last_line


def test_the_chain_weighs_rho_a_l_and_its_springs_are_ei_over_l(backend):
    leo = backend.scenario.leo
    model = backend.model
    segments = [model.body(rod_body(k)).id for k in range(backend.rod.segments)]
    assert model.body_mass[segments].sum() == pytest.approx(leo.mass_kg, rel=1e-9)
    ell = leo.length_m / backend.rod.segments
    assert model.jnt_stiffness[model.jnt_type == mujoco.mjtJoint.mjJNT_BALL] == pytest.approx(
        leo.bending_stiffness_nm2 / ell
    )


def _collide(model: mujoco.MjModel, a: str, b: str) -> bool:
    """MuJoCo's contact filter: either geom's type bits meet the other's affinity bits."""
    ga, gb = model.geom(a), model.geom(b)
    return bool(ga.contype & gb.conaffinity) or bool(gb.contype & ga.conaffinity)


def test_a_round_rod_collides_as_boxes_and_is_seen_as_capsules(backend):
    model = backend.model
    n = backend.rod.segments
    boxes = [model.geom(f"rod_geom_{k}") for k in range(n)]
    capsules = [model.geom(f"rod_round_{k}") for k in range(n)]
    assert all(g.type == mujoco.mjtGeom.mjGEOM_BOX and g.group == 3 for g in boxes)  # group 3: not rendered
    # a segment next to an end shorter than the radius is a ball there: no cap reaches past the end
    seen = [mujoco.mjtGeom.mjGEOM_CAPSULE if np.ptp(backend.rod.capsule_axis(k)) > 1e-6 else mujoco.mjtGeom.mjGEOM_SPHERE
            for k in range(n)]
    assert [g.type for g in capsules] == seen and all(g.group == 0 for g in capsules)
    assert seen.count(mujoco.mjtGeom.mjGEOM_CAPSULE) >= n - 2
    for other in ("rod_geom_9", "-y_wall", "table", "left_palm", "left_finger_-y"):
        assert _collide(model, "rod_geom_3", other) and not _collide(model, "rod_round_3", other)


def test_with_finger_contact_round_the_fingers_meet_the_capsules_and_all_else_the_boxes():
    sim = MuJoCoBackend(short_scenario(engine={"mujoco": {"finger_contact": "round"}}))
    model = sim.model
    assert not _collide(model, "rod_geom_3", "left_finger_-y") and _collide(model, "rod_round_3", "left_finger_-y")
    assert _collide(model, "rod_geom_3", "rod_geom_9") and _collide(model, "rod_geom_3", "left_palm")
    assert not any(_collide(model, "rod_round_3", other) for other in ("rod_geom_9", "rod_round_9", "-y_wall", "table"))
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_MIDPHASE  # closed fingers move inside their body's tree
    sim.close()


def test_round_and_square_rods_collide_with_everything_as_one_geom():
    for spec, contact, kind in (("PEF-400", "round", mujoco.mjtGeom.mjGEOM_CAPSULE), ("PUF-400", "box", mujoco.mjtGeom.mjGEOM_BOX)):
        sim = MuJoCoBackend(short_scenario(spec, engine={"mujoco": {"rod_contact": contact, "finger_contact": "round"}}))
        model = sim.model
        assert model.geom("rod_geom_3").type == kind
        for other in ("rod_geom_9", "+x_wall", "table", "left_palm", "left_finger_+y"):
            assert _collide(model, "rod_geom_3", other)
        sim.close()


def test_the_rod_starts_on_the_table_where_the_scenario_puts_it(backend):
    nodes = backend.true_centreline()
    radius = backend.scenario.leo.width_m / 2
    assert nodes[:, 2] == pytest.approx(radius, abs=2e-4)  # resting on the table top, z = 0
    assert nodes[:, 1] == pytest.approx(ROD_Y_M, abs=2e-4)
    assert nodes[0, 0] == pytest.approx(ROD_FIRST_END_X_M, abs=2e-4)
    assert nodes[0, 0] - nodes[-1, 0] == pytest.approx(backend.scenario.leo.length_m, abs=1e-3)


def test_depth_frames_back_project_onto_the_table_the_walls_and_the_rod():
    sim = MuJoCoBackend(short_scenario(camera=CameraSpec(noise_m=0.0, dropout=0.0)))
    frame = sim.capture()
    sim.close()
    assert frame.depth.shape == (sim.scenario.camera.height, sim.scenario.camera.width)
    assert np.allclose(frame.K, sim.scenario.camera.K) and np.allclose(frame.T_box_camera, sim.scenario.camera.T_box_camera)
    v, u = np.nonzero(frame.depth > 0)
    z = frame.depth[v, u]
    rays = np.linalg.inv(frame.K) @ np.vstack([u, v, np.ones_like(u)])
    points = (frame.T_box_camera[:3, :3] @ (rays * z) + frame.T_box_camera[:3, 3:4]).T
    box = sim.box
    on_table = (points[:, 1] > box.width_m / 2 + 0.03) & (points[:, 1] < 0.4)  # beyond the box's +y wall
    assert on_table.sum() > 10_000
    assert np.abs(points[on_table, 2]).max() < 1e-3
    rod_top = (np.abs(points[:, 1] - ROD_Y_M) < 0.002) & (points[:, 0] < ROD_FIRST_END_X_M - 0.05) & (
        points[:, 0] > ROD_FIRST_END_X_M - 0.35
    )
    assert rod_top.sum() > 100
    assert points[rod_top, 2] == pytest.approx(sim.scenario.leo.width_m, abs=1.5e-3)
    # The camera sees the round rod, not the box it collides as: 15 mm off its axis the top is
    # r·(1 − √(1 − 0.79²)) ≈ 7 mm lower (a box's would be level with the axis' top).
    radius = sim.scenario.leo.width_m / 2
    flank = (np.abs(points[:, 1] - (ROD_Y_M + 0.015)) < 0.001) & (
        np.abs(points[:, 0] - (ROD_FIRST_END_X_M - 0.2)) < 0.15
    )
    assert flank.sum() > 50
    assert np.median(points[flank, 2]) == pytest.approx(radius + math.sqrt(radius**2 - 0.015**2), abs=1.5e-3)
    wall_top = (np.abs(points[:, 0]) < 0.1) & (np.abs(points[:, 1] - (box.width_m / 2 + 0.0025)) < 0.001)
    assert wall_top.sum() > 50
    assert points[wall_top, 2] == pytest.approx(box.height_m, abs=1e-3)


def test_a_point_projects_where_the_intrinsics_say():
    camera = CameraSpec(noise_m=0.0, dropout=0.0)
    sim = MuJoCoBackend(short_scenario(camera=camera))
    root = ET.fromstring(sim.mjcf)
    target = np.array([0.05, 0.08, 0.3])
    ET.SubElement(root.find("worldbody"), "geom", type="sphere", size="0.02", pos=" ".join(map(str, target)),
                  contype="0", conaffinity="0")
    model = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    renderer = DepthCamera(model, camera, np.random.default_rng(0))
    depth = renderer.ideal_depth(data)
    renderer.close()
    sim.close()
    in_camera = np.linalg.inv(camera.T_box_camera) @ np.append(target, 1.0)
    expected = (camera.K @ in_camera[:3])[:2] / in_camera[2]
    v, u = np.nonzero((depth > 0) & (depth < in_camera[2] + 0.02))
    # The image of a sphere is an ellipse centred a little outwards of the projected centre:
    # by ~(r/z)² of its offset from the principal point, here < 0.2 px.
    assert abs(u.mean() - expected[0]) < 0.3 and abs(v.mean() - expected[1]) < 0.3
    assert depth[v, u].min() == pytest.approx(in_camera[2] - 0.02, abs=2e-4)


def test_frames_carry_the_seeded_l515_noise():
    first, second = (MuJoCoBackend(short_scenario(seed=3)) for _ in range(2))
    a, b = first.capture(), second.capture()
    ideal = first._camera.ideal_depth(first.data)
    first.close()
    second.close()
    assert np.array_equal(a.depth, b.depth)
    seen = ideal > 0  # beyond the table's edge nothing returns
    dropped = (a.depth == 0) & seen
    assert dropped.sum() / seen.sum() == pytest.approx(first.scenario.camera.dropout, abs=0.005)
    kept = (a.depth > 0) & seen
    relative = (a.depth[kept] - ideal[kept]) / ideal[kept]  # a time-of-flight camera: σ grows with the range
    assert relative.std() == pytest.approx(first.scenario.camera.noise_m, rel=0.05)


@pytest.mark.parametrize("code", sorted(MATERIALS))
def test_the_cantilever_droops_as_the_elastica(code):
    leo = parse_object(f"{code}-300")
    result = cantilever(leo)
    assert result.droop_m / elastica_droop_m(leo, leo.length_m) == pytest.approx(1.0, abs=0.02)


def test_the_small_droop_limit_is_the_linear_beam():
    """A short stiff cantilever: the tip falls w·L⁴/(8·E·I)."""
    leo = parse_object("PEF-150")
    weight = leo.material.density_kg_m3 * 9.81 * leo.section.area_m2
    linear = weight * leo.length_m**4 / (8 * leo.bending_stiffness_nm2)
    assert cantilever(leo).droop_m == pytest.approx(linear, rel=0.02)
    assert math.isfinite(linear)


def test_the_pillow_seen_from_above_ends_at_its_ends():
    """The 98 mm pillow in 30 mm segments: no capsule's cap shows past the object's ends, so the
    first look measures its length (it read 636 of 600 mm when the end segments' neighbours'
    caps stuck out 19 mm at each end) and its skeleton ends where the object does."""
    scenario = Scenario(parse_object("NL-600"), parse_box("314x232x80"))
    sim = MuJoCoBackend(scenario)
    try:
        seen = perceive(sim.capture(), scenario.box)
        truth = sim.true_centreline()
    finally:
        sim.close()
    assert seen.ok
    assert seen.length_m == pytest.approx(0.6, rel=0.01)
    ends = seen.skeleton[[0, -1], :2]
    assert np.linalg.norm(ends - truth[[0, -1], :2], axis=1).max() < 0.006
