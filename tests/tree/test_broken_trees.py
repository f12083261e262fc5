"""The corpus of broken tree files: each names its expected error in a first-line comment,
``# expect: FILE:LINE: TEXT``; loading must report exactly that place and say that."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from leobt.cli.main import main
from leobt.tree import TreeError, load_tree

CORPUS = Path(__file__).resolve().parents[1] / "trees_broken"
FILES = sorted(CORPUS.glob("*.yaml"))
EXPECT = re.compile(r"^# expect: (?P<file>[^:]+):(?P<line>\d+): (?P<text>.+)$")


def expectation(path: Path) -> tuple[str, int, str]:
    first = path.read_bytes().split(b"\n", 1)[0].decode("utf-8")
    match = EXPECT.match(first)
    assert match, f"{path.name} has no '# expect: FILE:LINE: TEXT' header"
    return match["file"], int(match["line"]), match["text"]


def test_the_corpus_is_large_enough():
    assert len(FILES) >= 20


@pytest.mark.parametrize("path", FILES, ids=[path.name for path in FILES])
def test_each_broken_file_reports_its_expected_error(path):
    file, line, text = expectation(path)
    with pytest.raises(TreeError) as caught:
        load_tree(path)
    problems = caught.value.problems
    matching = [p for p in problems if Path(p.file).name == file and p.line == line and text in p.message]
    assert matching, "\n".join(map(str, problems))


@pytest.mark.parametrize("path", FILES, ids=[path.name for path in FILES])
def test_validate_prints_one_line_per_error_and_exits_2(path, capsys):
    assert main(["validate", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert lines and all(re.match(r"^\S+:\d+: error: \S", line) for line in lines), err
    assert "Traceback" not in err


def test_a_tree_with_too_many_nodes_is_refused(tmp_path):
    path = tmp_path / "huge.yaml"
    path.write_text("root:\n  sequence:\n    children:\n" + "      - success\n" * 6000)
    with pytest.raises(TreeError, match="too large: more than 5000 nodes"):
        load_tree(path)


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(TreeError, match="nowhere.yaml:0: no such file"):
        load_tree(tmp_path / "nowhere.yaml")
