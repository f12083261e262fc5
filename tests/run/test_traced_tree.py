"""A trace's header carries its tree's files, and the tree loads back from them alone."""

from leobt.run.traced_tree import traced_tree, tree_sources
from leobt.tree import load_tree


def test_a_tree_with_a_subtree_in_another_directory_loads_back_from_the_header_alone(tmp_path):
    (tmp_path / "main").mkdir()
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "wait.yaml").write_text("root:\n  sequence:\n    name: wait\n    children:\n      - success\n      - success\n")
    root = tmp_path / "main" / "run.yaml"
    root.write_text("root:\n  sequence:\n    name: run\n    children:\n      - subtree: {file: ../parts/wait.yaml}\n      - failure\n")
    spec = load_tree(root)
    header = tree_sources(spec)
    assert header["tree_root"] == "main/run.yaml" and set(header["tree_sources"]) == {"main/run.yaml", "parts/wait.yaml"}
    root.unlink()
    (tmp_path / "parts" / "wait.yaml").unlink()
    loaded = traced_tree({"tree": str(root), **header}, tmp_path / "trace.jsonl")
    assert [node.path for node in loaded.walk()] == [node.path for node in spec.walk()]
