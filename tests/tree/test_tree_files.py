"""Every tree under trees/ loads, builds, matches the JSON Schema, and keeps file:line."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import py_trees
import pytest
import yaml

from leobt.backends.base import Capability
from leobt.cli.main import main
from leobt.tree import CapabilityError, build_tree, check_capabilities, load_tree, required_capabilities
from leobt.tree.registry import registry
from leobt.tree.schema import tree_schema

ROOT = Path(__file__).resolve().parents[2]
TREES = sorted((ROOT / "trees").glob("*.yaml"))


@pytest.mark.parametrize("path", TREES, ids=[path.name for path in TREES])
def test_every_tree_loads_builds_and_matches_the_schema(path):
    spec = load_tree(path)
    paths = [node.path for node in spec.walk()]
    assert len(paths) == len(set(paths))
    tree = build_tree(spec)
    assert isinstance(tree, py_trees.trees.BehaviourTree)
    jsonschema.validate(yaml.safe_load(path.read_text()), tree_schema())


@pytest.mark.parametrize("path", TREES, ids=[path.name for path in TREES])
def test_every_node_points_at_the_line_that_names_it(path):
    for node in load_tree(path).walk():
        line = node.file.read_text().splitlines()[node.line - 1]
        assert node.type in line, f"{node.where} ({node.path}): {line!r}"


def test_pack_is_the_papers_loop_over_the_four_behaviors():
    spec = load_tree(ROOT / "trees" / "pack.yaml")
    rounds = spec.node("pack/rounds")  # cycles, then presses; again if a press pushed part of it out
    assert rounds.type == "loop_until" and rounds.children[0].type == "nothing_outside_box"
    assert [child.name for child in spec.node("pack/rounds/round").children] == [
        "choose_active_arm", "roles", "cycles", "flatten-if-needed", "finish-if-inside"]
    # nothing outside: clear the view, a last look, presses while it stands up; seen outside
    # after that, the round ends and another lays it
    assert [child.name for child in spec.node("pack/rounds/round/finish-if-inside/finish").children] == [
        "clear-view", "final-look", "flat-when-free"]
    loop = spec.node("pack/rounds/round/cycles")
    assert loop.type == "loop_until" and loop.children[0].type == "nothing_outside_box"
    cycle = [child.name for child in spec.node("pack/rounds/round/cycles/cycle").children]
    assert cycle[1:4] == ["grasp-tries", "place", "release"]
    tries = spec.node("pack/rounds/round/cycles/cycle/grasp-tries")  # a missed grasp: reset, look again, try again
    assert tries.type == "recover" and [child.name for child in tries.children] == ["plan-and-grasp", "look-again"]
    assert [child.name for child in spec.node("pack/rounds/round/cycles/cycle/grasp-tries/plan-and-grasp").children] == [
        "plan_references", "grasp"]
    assert [node.subtree.name for node in spec.walk() if node.subtree] == [
        "grasp.yaml", "place.yaml", "release.yaml", "change.yaml", "press.yaml", "press.yaml"]  # the last: flat-when-free
    assert spec.root.children[-1].type == "e_converged"
    assert required_capabilities(spec) == {Capability.MOTION, Capability.GRIPPER, Capability.CAMERA}


def test_a_backend_without_a_camera_is_refused_naming_the_node():
    spec = load_tree(ROOT / "trees" / "pack.yaml")
    with pytest.raises(CapabilityError) as caught:
        check_capabilities(spec, {Capability.MOTION, Capability.GRIPPER}, "backend 'blind'")
    lines = str(caught.value).splitlines()
    # the seven observe nodes (first look, the look before a grasp is tried again, each cycle's
    # look, the look again after a change, the look after a last press, final look, the look
    # after a press when free) and the five looks' object_at_rest
    assert len(lines) == 12
    assert all(("observe" in line or "object_at_rest" in line) and "needs camera, which backend 'blind' lacks" in line for line in lines)
    assert sum("pack.yaml:" in line for line in lines) == 10 and sum("change.yaml:" in line for line in lines) == 2


def test_the_schema_refuses_what_the_loader_refuses():
    schema = tree_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    for bad in (
        {"root": {"sequnce": {"children": ["success"]}}},
        {"root": {"hover": {"arm": "active", "target": "grasp", "delta_h_m": "high"}}},
        {"root": {"leave": {"arm": "lefty"}}},
        {"root": "success", "rooot": 1},
        {"root": {"retry": {"attempts": 0, "child": "success"}}},
    ):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, schema)


def test_nodes_json_lists_every_type_with_its_parameters(capsys):
    assert main(["nodes", "--json"]) == 0
    records = {record["type"]: record for record in json.loads(capsys.readouterr().out)}
    assert set(records) == set(registry())
    hover = {param["name"]: param for param in records["hover"]["params"]}
    assert hover["delta_h_m"]["default"] == 0.08 and hover["target"]["choices"] == ["grasp", "place", "fix", "press"]
    assert records["observe"]["capabilities"] == ["camera"]


def test_docs_describe_every_node_type_and_parameter():
    text = (ROOT / "docs" / "trees.md").read_text()
    for name, node_type in registry().items():
        assert f"`{name}`" in text, name
        for param in node_type.params:
            assert f"`{param.name}`" in text, f"{name}.{param.name}"
