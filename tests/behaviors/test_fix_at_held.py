"""fix_at_held: p^F ahead of p^L follows the active arm's jaws to where they hold the object."""

from __future__ import annotations

import numpy as np
from py_trees.blackboard import Blackboard
from scripted_backend import ScriptedBackend
from ticking import run_until_done, tree_from_yaml

from leobt.arms import Arm
from leobt.geometry.pose import Pose4
from leobt.geometry.reference_points import ReferenceParameters, fixing_from_held, reference_points
from leobt.geometry.template import spiral_template
from leobt.perception.hybrid_model import HybridModel
from leobt.perception.pipeline import Perception

TREE = "root:\n  fix_at_held: {name: aim}\n"


def third_cycle(scenario):
    """Right has placed PEF-972's third advance: p^F lies ahead of p^L, on the held tail."""
    template = spiral_template(scenario.box, scenario.leo)
    skeleton = np.column_stack([np.linspace(0.135, -0.165, 100), np.full(100, -0.17), np.full(100, 0.019)])
    refs = reference_points(template, 100, skeleton, Arm.RIGHT, previous_k=63)
    perception = Perception(True, "", skeleton=skeleton, outside_points=skeleton)
    for key, value in {"/model": HybridModel.build(perception, template), "/refs": refs, "/active": Arm.RIGHT}.items():
        Blackboard.set(key, value)
    return template, refs


def test_p_f_ahead_moves_with_the_jaws_and_says_how_far(scenario, tmp_path):
    template, refs = third_cycle(scenario)
    assert refs.f > refs.k
    backend = ScriptedBackend(scenario)
    held = Pose4(refs.placing.x - 0.004, refs.placing.y + 0.01, refs.placing.z, refs.placing.theta + 0.08)
    backend.poses[Arm.RIGHT] = held
    history = run_until_done(tree_from_yaml(TREE, tmp_path, backend), backend)
    assert history[-1]["aim"] == "SUCCESS"
    moved = Blackboard.get("/refs")
    assert moved == fixing_from_held(refs, held, template, ReferenceParameters())
    assert np.linalg.norm(moved.fixing.position[:2] - refs.fixing.position[:2]) > 0.003


def test_without_reference_points_it_fails(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    Blackboard.set("/active", Arm.RIGHT)
    history = run_until_done(tree_from_yaml(TREE, tmp_path, backend), backend)
    assert history[-1]["aim"] == "FAILURE"
