"""verify_robots() against `cairn verify --robots`: the same request through the service layer
(service/RobotVerify.h), so the document is the command's (timings masked) for every algorithm
and option, and a bad option is refused with the command's message."""

import pytest

import cairn
from conftest import cli, without_seconds

# Tiny designs the robot-level search takes in well under a second (bench/behaviour_snapshot.sh).
TINY = {
    "l3": "marker-edge = west\n#.\nM#\n",
    "tromino": "##\nM.\n",
    "bar4": "marker-edge = west\nM###\n",
    "sq2w": "marker-edge = west\n##\nM#\n",
    "tee": "marker-edge = south\n.#.\n#M#\n",
}
ALGORITHMS = ["1A", "1B", "1C", "2"]


@pytest.fixture
def tiny(tmp_path):
    def write(name):
        path = tmp_path / f"{name}.shape"
        path.write_text(TINY[name])
        return str(path), cairn.Shape.from_file(str(path))

    return write


def same(result, cli_doc):
    assert without_seconds(result.to_dict()) == without_seconds(cli_doc)


@pytest.mark.parametrize("name", sorted(TINY))
@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_robot_verify_equals_the_cli(tiny, name, algorithm):
    path, shape = tiny(name)
    code, doc = cli("verify", path, "--robots", "2", "--algorithm", algorithm)
    if code == 2:  # 1A without a marker edge: refused alike
        with pytest.raises(cairn.InputError) as e:
            cairn.verify_robots(shape, robots=2, algorithm=algorithm)
        assert e.value.file == path and e.value.message == doc["error"]["message"]
        return
    r = cairn.verify_robots(shape, robots=2, algorithm=algorithm)
    same(r, doc)
    assert r.verdict == doc["verdict"]
    assert code == {"correct": 0, "counterexample": 1, "incomplete": 3}[r.verdict]
    assert r.rules == doc["rules"] and r.states == doc["states"]
    assert str(r).startswith(doc["rules"])


# Each row: the command's options and verify_robots' keywords for the same request.
OPTIONS = [
    (["--robots", "2", "--algorithm", "1B", "--collisions", "wait"],
     dict(robots=2, algorithm="1B", collisions="wait")),
    (["--robots", "2", "--algorithm", "2", "--drop-on-robot"],
     dict(robots=2, algorithm="2", drop_on_robot=True)),
    (["--robots", "2", "--algorithm", "2", "--alg2-literal"],
     dict(robots=2, algorithm="2", alg2_literal=True)),
    (["--robots", "3", "--algorithm", "1C", "--symmetry"],
     dict(robots=3, algorithm="1C", symmetry=True)),
    (["--robots", "2", "--algorithm", "1B", "--ties", "first", "--symmetry"],
     dict(robots=2, algorithm="1B", ties="first", symmetry=True)),
    (["--robots", "2", "--algorithm", "1B", "--abstract-memory"],
     dict(robots=2, algorithm="1B", abstract_memory=True)),
    (["--robots", "3", "--algorithm", "1B", "--max-states", "40"],
     dict(robots=3, algorithm="1B", max_states=40)),
    (["--robots", "any", "--algorithm", "1A"], dict(robots="any", algorithm="1A")),
    (["--robots", "2", "--algorithm", "1B", "--marker", "1,1"],
     dict(robots=2, algorithm="1B", marker="1,1")),
]


@pytest.mark.parametrize("args,kwargs", OPTIONS)
def test_robot_verify_options_equal_the_cli(tiny, args, kwargs):
    path, shape = tiny("sq2w")
    _, doc = cli("verify", path, *args)
    r = cairn.verify_robots(shape, **kwargs)
    same(r, doc)
    assert r.limit == doc.get("limit")


def test_a_robot_limit_names_what_may_finish_the_run(tiny):
    path, shape = tiny("bar4")
    code, doc = cli("verify", path, "--robots", "3", "--algorithm", "1B", "--max-states", "20")
    r = cairn.verify_robots(shape, robots=3, algorithm="1B", max_states=20)
    assert code == 3 and r.verdict == "incomplete" and r.limit == "states"
    same(r, doc)
    # The alternatives the command lists (the memory abstraction, robot symmetry) are the run's.
    assert r.to_dict()["limit_detail"]["instead"] == doc["limit_detail"]["instead"] != []


def test_a_robot_counterexample_is_drawn(tiny):
    import xml.etree.ElementTree as ET

    # The literal Alg 2 fails on the tromino (bench/behaviour_snapshot.sh records it).
    path, shape = tiny("tromino")
    code, doc = cli("verify", path, "--robots", "2", "--algorithm", "2", "--alg2-literal")
    r = cairn.verify_robots(shape, robots=2, algorithm="2", alg2_literal=True)
    assert code == 1 and r.verdict == "counterexample"
    same(r, doc)
    svg = r._repr_svg_()
    assert ET.fromstring(svg).tag.endswith("svg") and 'class="block"' in svg
    assert "counterexample" in str(r)


BAD_ROBOT_CALLS = [
    (dict(algorithm="9"), "--algorithm"),
    (dict(algorithm="1B", alg2_literal=True), "--alg2-literal"),
    (dict(algorithm="1B", collisions="bump"), "--collisions"),
    (dict(algorithm="1B", ties="never"), "--ties"),
    (dict(robots="any", algorithm="1A", symmetry=True), "--robots"),
    (dict(robots=0, algorithm="1A"), "--robots"),
    (dict(robots=65, algorithm="1A"), "--robots"),
    (dict(algorithm="1A", abstract_memory=True), "--abstract-memory"),
    (dict(algorithm="1A", marker="9,9"), None),
]


@pytest.mark.parametrize("kwargs,option", BAD_ROBOT_CALLS)
def test_bad_robot_options_raise_the_cli_s_input_error(tiny, kwargs, option):
    path, shape = tiny("sq2w")
    args = ["--robots", str(kwargs.get("robots", 2)), "--algorithm", kwargs["algorithm"]]
    for key, flag in [("collisions", "--collisions"), ("ties", "--ties"), ("marker", "--marker")]:
        if key in kwargs:
            args += [flag, kwargs[key]]
    for key, flag in [("alg2_literal", "--alg2-literal"), ("symmetry", "--symmetry"),
                      ("abstract_memory", "--abstract-memory")]:
        if kwargs.get(key):
            args.append(flag)
    code, doc = cli("verify", path, *args)
    with pytest.raises(cairn.InputError) as e:
        cairn.verify_robots(shape, **kwargs)
    assert code == 2
    assert e.value.file == (option or path)
    if option not in ("--robots", "--ties"):  # CLI11 checks those two itself, in its own words
        assert e.value.message == doc["error"]["message"]
