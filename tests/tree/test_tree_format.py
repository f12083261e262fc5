"""Features of the format: inherited defaults, blackboard remapping, names, and drawing."""

from __future__ import annotations

from pathlib import Path

import py_trees
import pytest

from leobt.arms import Arm
from leobt.cli.main import main
from leobt.tree import build_tree, load_tree
from leobt.tree.render import STATUS_COLOURS, to_ascii, to_dot

ROOT = Path(__file__).resolve().parents[2]
PACK = ROOT / "trees" / "pack.yaml"


def write(directory: Path, name: str, text: str) -> Path:
    path = directory / name
    path.write_text(text, encoding="utf-8")
    return path


HOVER = "hover: {arm: active, target: grasp}"


def test_defaults_flow_into_subtrees_with_the_nearest_winning(tmp_path):
    write(tmp_path, "plain.yaml", f"root:\n  {HOVER}\n")
    write(tmp_path, "own.yaml", f"defaults: {{delta_h_m: 0.06}}\nroot:\n  {HOVER}\n")
    main_file = write(tmp_path, "main.yaml", f"""
defaults: {{delta_h_m: 0.05}}
root:
  sequence:
    children:
      - subtree: {{file: plain.yaml, name: inherited}}
      - subtree: {{file: own.yaml, name: own}}
      - subtree: {{file: own.yaml, name: site, defaults: {{delta_h_m: 0.07}}}}
      - hover: {{arm: active, target: grasp, delta_h_m: 0.09, name: explicit}}
      - sequence:
          name: scoped
          defaults: {{delta_h_m: 0.03}}
          children: [{{ {HOVER} }}]
""")
    spec = load_tree(main_file)
    heights = {node.path: node.params["delta_h_m"] for node in spec.walk() if node.type == "hover"}
    assert heights == {
        "sequence/inherited": 0.05,  # the includer's defaults
        "sequence/own": 0.06,  # the file's own defaults win over inherited ones
        "sequence/site": 0.07,  # the include site wins over the file's
        "sequence/explicit": 0.09,  # a node's own parameter wins over every default
        "sequence/scoped/hover-grasp": 0.03,  # a node's defaults apply below it
    }
    assert load_tree(tmp_path / "plain.yaml").root.params["delta_h_m"] == 0.08  # the type's default


def test_remapping_a_subtree_renames_the_keys_its_nodes_use(tmp_path):
    write(tmp_path, "swap.yaml", "root:\n  swap_roles: {remap: {/assistant: /spare}}\n")
    main_file = write(tmp_path, "main.yaml", "root:\n  subtree: {file: swap.yaml, remap: {/active: /left_role, /spare: /other}}\n")
    spec = load_tree(main_file)
    assert spec.root.remap == {"/active": "/left_role", "/assistant": "/other"}
    py_trees.blackboard.Blackboard.clear()
    py_trees.blackboard.Blackboard.set("/left_role", Arm.LEFT)
    py_trees.blackboard.Blackboard.set("/other", Arm.RIGHT)
    tree = build_tree(spec)
    tree.tick()
    assert tree.root.status == py_trees.common.Status.SUCCESS
    assert py_trees.blackboard.Blackboard.get("/left_role") is Arm.RIGHT
    assert py_trees.blackboard.Blackboard.get("/other") is Arm.LEFT
    assert not py_trees.blackboard.Blackboard.exists("/active")
    py_trees.blackboard.Blackboard.clear()


def test_default_names_are_numbered_among_siblings(tmp_path):
    spec = load_tree(write(tmp_path, "t.yaml", "root:\n  sequence:\n    children: [success, success, {success: {name: success-2}}]\n"))
    assert [child.name for child in spec.root.children] == ["success", "success-3", "success-2"]


def drawn_nodes(graph) -> list:
    """The graph's own nodes, without Graphviz's attribute defaults ('node', 'edge')."""
    return [node for node in graph.get_nodes() if node.get_name() not in ("node", "edge", "graph")]


def test_the_diagram_draws_every_node_and_one_cluster_per_included_file():
    spec = load_tree(PACK)
    nodes = list(spec.walk())
    graph = to_dot(spec)
    assert len(graph.get_subgraphs()) == 6 and len(graph.get_edges()) == len(nodes) - 1  # press.yaml twice
    drawn = sum(len(drawn_nodes(sub)) for sub in graph.get_subgraphs()) + len(drawn_nodes(graph))
    inside = sum(1 for node in nodes if node.subtree for _ in node.walk())
    # grasp: its movements and root; place: the room at p^L (selector; assistant_clear_of; a
    # sequence of four movements), the carry (selector; a sequence of places_object_end and a
    # Hover; one of inverter, places_object_end and a Hover), the Approach, root; release:
    # fix_at_held, 4 movements, the last cycle's hold (selector, inverter, places_object_end,
    # hold_for_set), root; change: 3 movements, swap_roles, the look again (retry, sequence,
    # object_at_rest, observe) and its root; press (after the loop, and when free): plan_press,
    # 6 movements, hold_for_set, root
    assert drawn == len(nodes) and inside == 3 + 1 + (1 + 1 + 5) + (1 + 3 + 4) + 1 + 1 + 5 + 4 + 1 + 8 + 1 + 2 * (8 + 1)
    collapsed = to_dot(spec, collapse=True)
    assert len(drawn_nodes(collapsed)) == len(nodes) - (inside - 6) and not collapsed.get_subgraphs()
    assert "m(r̄, Open, Reset)" in graph.to_string()


def test_statuses_colour_the_nodes_by_path():
    spec = load_tree(PACK)
    dot = to_dot(spec, statuses={"pack/rounds/round/cycles/cycle/grasp-tries/plan-and-grasp/grasp/hover-grasp": "RUNNING", "pack/first-look": "FAILURE"}).to_string()
    assert dot.count(STATUS_COLOURS["RUNNING"]) == 1 and dot.count(STATUS_COLOURS["FAILURE"]) == 1
    outline = to_ascii(spec, statuses={"pack/rounds/round/cycles": "RUNNING"})
    assert "↻ cycles  [loop_until]  RUNNING" in outline
    assert len(outline.splitlines()) == sum(1 for _ in spec.walk())


@pytest.mark.parametrize("suffix", [".svg", ".png", ".dot"])
def test_render_writes_the_whole_loop(tmp_path, suffix, capsys):
    output = tmp_path / f"pack{suffix}"
    assert main(["render", str(PACK), "-o", str(output)]) == 0
    data = output.read_bytes()
    magic = {".svg": b"<svg", ".png": b"\x89PNG", ".dot": b"digraph"}[suffix]
    assert magic in data[:400]
    if suffix != ".png":
        text = data.decode().replace("&#45;", "-")  # SVG escapes '-'
        assert all(name in text for name in ("hover-grasp", "change-if-needed", "e_converged"))


def test_render_needs_an_output(capsys):
    assert main(["render", str(PACK)]) == 2
    assert "give -o FILE" in capsys.readouterr().err
