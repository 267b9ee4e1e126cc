"""Shape: reading, building from cells and arrays, writing, and the errors of malformed input."""

import pathlib
import xml.etree.ElementTree as ET

import pytest

import cairn
from conftest import BINARY, SHAPES, cli

TEE = "name = tee\nmarker-edge = south\n######\n######\n..##..\n..M#..\n"


def test_from_file_reads_the_design():
    s = cairn.Shape.from_file("shapes/default.shape")
    assert len(s) == 16
    assert s.name == "tee"
    assert s.marker_edge == "south"
    assert s.robot_width == 1.0
    assert s.file == "shapes/default.shape"
    assert (0, 0) in s.cells and (1, 0) in s.cells and (-2, 3) in s.cells


def test_from_text_equals_the_file_and_to_text_round_trips():
    s = cairn.Shape.from_text(TEE)
    assert s == cairn.Shape.from_file("shapes/default.shape")
    assert cairn.Shape.from_text(s.to_text()) == s
    assert s.file == "<text>"


def test_from_cells_takes_pairs_with_the_marker_among_them():
    s = cairn.Shape.from_cells([(5, 5), (6, 5), (6, 6)], marker=(5, 5))
    assert sorted(s.cells) == [(0, 0), (1, 0), (1, 1)]
    t = cairn.Shape.from_cells([(5, 5), (6, 5), (6, 6)], marker=(6, 6), marker_edge="north",
                               robot_width=1.5, name="hook")
    assert sorted(t.cells) == [(-1, -1), (0, -1), (0, 0)]
    assert t.marker_edge == "north" and t.robot_width == 1.5 and t.name == "hook"


def test_from_cells_reads_a_boolean_array_as_a_grid():
    np = pytest.importorskip("numpy")
    grid = np.array([[1, 1, 1, 1, 1, 1],
                     [1, 1, 1, 1, 1, 1],
                     [0, 0, 1, 1, 0, 0],
                     [0, 0, 1, 1, 0, 0]], dtype=bool)
    s = cairn.Shape.from_cells(grid, marker=(3, 2), marker_edge="south", name="tee")
    assert s == cairn.Shape.from_file("shapes/default.shape")
    with pytest.raises(TypeError):
        cairn.Shape.from_cells(grid.astype(int), marker=(3, 2))
    with pytest.raises(ValueError):
        cairn.Shape.from_cells(np.ones((2, 2, 2), dtype=bool), marker=(0, 0))


def test_from_cells_refuses_what_a_file_cannot_say():
    with pytest.raises(cairn.InputError, match="marker is not one of the cells"):
        cairn.Shape.from_cells([(0, 0), (1, 0)], marker=(2, 0))
    with pytest.raises(cairn.InputError, match="given twice"):
        cairn.Shape.from_cells([(0, 0), (1, 0), (1, 0)], marker=(0, 0))
    with pytest.raises(cairn.InputError, match="marker_edge"):
        cairn.Shape.from_cells([(0, 0)], marker=(0, 0), marker_edge="up")
    with pytest.raises(cairn.InputError):
        cairn.Shape.from_cells([(0, 0)], marker=(0, 0), robot_width=-1)
    with pytest.raises(cairn.InputError, match="must be a pair of integers"):
        cairn.Shape.from_cells([(0, 0, 0)], marker=(0, 0))


def test_parse_errors_name_file_line_and_column():
    with pytest.raises(cairn.InputError) as e:
        cairn.Shape.from_text("name = x\n##\n#X\n", name="mine.shape")
    assert (e.value.file, e.value.line, e.value.column) == ("mine.shape", 3, 2)
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith("mine.shape:3:2: ")
    with pytest.raises(cairn.InputError) as e:
        cairn.Shape.from_file("shapes/no-such.shape")
    assert (e.value.file, e.value.line, e.value.column) == ("shapes/no-such.shape", None, None)


@pytest.mark.parametrize("path", sorted(str(p.relative_to(SHAPES.parent))
                                        for p in (SHAPES / "invalid-input").glob("*.shape")))
def test_every_malformed_file_fails_as_the_cli_says(path):
    code, doc = cli("validate", path)
    assert code == 2
    with pytest.raises(cairn.InputError) as e:
        cairn.Shape.from_file(path)
    error = doc["error"]
    assert e.value.file == error["file"]
    assert e.value.line == error.get("line")
    assert e.value.column == error.get("column")
    assert e.value.message == error["message"]


def test_the_picture_is_svg():
    svg = cairn.Shape.from_file("shapes/default.shape")._repr_svg_()
    assert ET.fromstring(svg).tag.endswith("svg")
