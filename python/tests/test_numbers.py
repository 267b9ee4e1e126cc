"""Every number the module takes is checked as the command checks its option: the same message,
cairn.InputError for every bad value (never pybind's "Unable to cast" or a MemoryError), and
coordinates at the ends of int's range give the design's bounding-box error, not an overflow."""

import math

import pytest

import cairn
from conftest import SHAPES, cli

TEE = SHAPES / "default.shape"


def error_of(call):
    with pytest.raises(cairn.InputError) as info:
        call()
    return info.value


def cli_error(*args):
    code, doc = cli(*args)
    assert code == 2, doc
    return doc["error"]


@pytest.fixture(scope="module")
def shape():
    return cairn.Shape.from_file(str(TEE))


# (python call, the command's arguments): each pair must be refused with one message.
CASES = [
    (lambda s: cairn.verify(s, max_states=-1), ["verify", TEE, "--rules", "row", "--max-states", "-1"]),
    (lambda s: cairn.verify(s, max_states=2**70),
     ["verify", TEE, "--rules", "row", "--max-states", str(2**70)]),
    (lambda s: cairn.verify(s, threads=257), ["verify", TEE, "--rules", "row", "--threads", "257"]),
    (lambda s: cairn.verify(s, threads=-1), ["verify", TEE, "--rules", "row", "--threads", "-1"]),
    (lambda s: cairn.verify(s, threads=2.5), ["verify", TEE, "--rules", "row", "--threads", "2.5"]),
    (lambda s: cairn.verify(s, time_limit=math.inf), ["verify", TEE, "--rules", "row", "--time-limit", "inf"]),
    (lambda s: cairn.verify(s, time_limit=math.nan), ["verify", TEE, "--rules", "row", "--time-limit", "nan"]),
    (lambda s: cairn.verify(s, time_limit=-1), ["verify", TEE, "--rules", "row", "--time-limit", "-1"]),
    (lambda s: cairn.verify(s, max_memory=-1), ["verify", TEE, "--rules", "row", "--max-memory", "-1"]),
    (lambda s: cairn.simulate(s, algorithm="1B", seed=99999999999999999999999),
     ["simulate", TEE, "--algorithm", "1B", "--seed", "99999999999999999999999"]),
    (lambda s: cairn.simulate(s, algorithm="1B", max_ticks=-1),
     ["simulate", TEE, "--algorithm", "1B", "--max-ticks", "-1"]),
    (lambda s: cairn.simulate(s, algorithm="1B", robots=0), ["simulate", TEE, "--algorithm", "1B", "--robots", "0"]),
    (lambda s: cairn.simulate(s, algorithm="1B", runs=-5), ["simulate", TEE, "--algorithm", "1B", "--runs", "-5"]),
    (lambda s: cairn.simulate(s, algorithm="1B", travel_ticks=1.5),
     ["simulate", TEE, "--algorithm", "1B", "--travel-ticks", "1.5"]),
    (lambda s: cairn.simulate(s, algorithm="1B", drop_rate=math.nan),
     ["simulate", TEE, "--algorithm", "1B", "--drop-rate", "nan"]),
    (lambda s: cairn.plan(s, robots=0), ["plan", TEE, "--robots", "0"]),
    (lambda s: cairn.plan(s, seed=-1), ["plan", TEE, "--seed", "-1"]),
    (lambda s: cairn.plan(s, max_states=-1), ["plan", TEE, "--max-states", "-1"]),
    (lambda s: cairn.plan(s, drop_time_budget=0), ["plan", TEE, "--drop-time-budget", "0"]),
    (lambda s: cairn.plan(s, drop_time_budget=math.inf), ["plan", TEE, "--drop-time-budget", "inf"]),
    (lambda s: cairn.sweep(-1), ["sweep", "--rules", "row", "--max-cells", "-1"]),
    (lambda s: cairn.sweep(31), ["sweep", "--rules", "row", "--max-cells", "31"]),
    (lambda s: cairn.sweep(3, min_cells=-1), ["sweep", "--rules", "row", "--max-cells", "3", "--min-cells", "-1"]),
    (lambda s: cairn.sweep(3, threads=100000), ["sweep", "--rules", "row", "--max-cells", "3", "--threads", "100000"]),
    (lambda s: cairn.sweep(3, time_limit=math.inf), ["sweep", "--rules", "row", "--max-cells", "3", "--time-limit", "inf"]),
    (lambda s: cairn.validate(s, robot_width=math.nan), ["validate", TEE, "--robot-width", "nan"]),
    (lambda s: cairn.validate(s, robot_width=0), ["validate", TEE, "--robot-width", "0"]),
]


@pytest.mark.parametrize("call,args", CASES, ids=[" ".join(map(str, a[3:] if a[0] != "sweep" else a[1:]))
                                                  for _, a in CASES])
def test_the_same_check_and_message_as_the_command(shape, call, args):
    error = error_of(lambda: call(shape))
    expected = cli_error(*args)
    # The command's parse error is "OPTION: MESSAGE"; the module's InputError names the option
    # as its file, which str() puts in front.
    if expected["file"] is None:
        assert str(error) == expected["message"]
    else:
        assert (error.file, error.message) == (expected["file"], expected["message"])
    assert error.file == args[-2]


def test_bools_and_strings_are_not_counts(shape):
    for value in (True, "2", None):
        error = error_of(lambda: cairn.verify(shape, threads=value))
        assert error.file == "--threads"
        assert error.message.startswith("expected a whole number from 0 to 256, not ")


def test_coordinates_at_the_ends_of_int_give_the_bounding_box_error():
    for cells, marker, box in [
        ([(0, 0), (2**31 - 1, 0)], (0, 0), "2147483648 x 1"),
        ([(0, 0), (2**31 - 1, 2**31 - 1)], (0, 0), "2147483648 x 2147483648"),
        ([(-2**31, 0), (2**31 - 1, 0)], (-2**31, 0), "4294967296 x 1"),
    ]:
        error = error_of(lambda: cairn.Shape.from_cells(cells, marker=marker))
        assert error.message == f"design bounding box of {box} sites exceeds the limit of 5000 x 5000"


def test_cells_that_are_not_pairs_of_ints_are_input_errors():
    for cells, marker in [([(0.5, 0)], (0, 0)), ([(0, 0)], (0, 0.0)), ([(2**31, 0)], (2**31, 0)),
                          ([(True, 0)], (True, 0)), ([(0, 0, 0)], (0, 0))]:
        error = error_of(lambda: cairn.Shape.from_cells(cells, marker=marker))
        assert "must be a pair of integers from -2147483648 to 2147483647" in error.message
    error = error_of(lambda: cairn.replay(cairn.Shape.from_file(str(TEE)), [(0, 1.5)]))
    assert error.file == "--trace"


def test_names_hold_no_control_character():
    for name in ("a\0b", "two\nlines", "esc\x1b[31m", "del\x7f"):
        error = error_of(lambda: cairn.Shape.from_cells([(0, 0), (1, 0)], marker=(0, 0), name=name))
        assert error.message.endswith("in the name; a name is printable text on one line")
        error = error_of(lambda: cairn.Shape.from_text("M#\n", name=name))
        assert "control character" in error.message
    shape = cairn.Shape.from_cells([(0, 0), (1, 0)], marker=(0, 0), name="tab\tok")
    assert "tab\tok" in shape.to_text()


def test_robot_width_of_a_design_from_cells_is_checked():
    for width in (math.inf, math.nan, 0, -1, 2e6):
        error = error_of(lambda: cairn.Shape.from_cells([(0, 0), (1, 0)], marker=(0, 0), robot_width=width))
        assert error.message.startswith("expected a ")
