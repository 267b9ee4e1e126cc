"""Every function against the command it wraps: to_dict() is the CLI's --json document (timings
masked) on the shape library, and the attributes say what the document says."""

import xml.etree.ElementTree as ET

import pytest

import cairn
from conftest import SHAPES, cli, library, without_seconds

# Small designs, so that the whole suite stays within seconds.
SMALL = library(12, valid_only=False)
VALID_SMALL = library(16)


def same(result, cli_doc):
    assert without_seconds(result.to_dict()) == without_seconds(cli_doc)


def well_formed_pictures(result):
    assert ET.fromstring(result._repr_svg_()).tag.endswith("svg")
    html = result._repr_html_()
    assert html.startswith("<div") and "<svg" in html
    ET.fromstring(html)  # the notebook's HTML is XML as well


# ---- validate ----------------------------------------------------------------------------------

@pytest.mark.parametrize("path", library(40, valid_only=False))
def test_validate_equals_the_cli(path):
    code, doc = cli("validate", path)
    r = cairn.validate(cairn.Shape.from_file(path))
    same(r, doc)
    assert r.valid == (code == 0) == doc["valid"]
    assert [p["kind"] for p in r.problems] == [p["kind"] for p in doc["problems"]]


@pytest.mark.parametrize("path", VALID_SMALL[::3])
@pytest.mark.parametrize("algorithm", ["1A", "1B", "2"])
def test_validate_for_an_algorithm_and_width_equals_the_cli(path, algorithm):
    _, doc = cli("validate", path, "--algorithm", algorithm, "--robot-width", "1.5")
    same(cairn.validate(cairn.Shape.from_file(path), robot_width=1.5, algorithm=algorithm), doc)


def test_validate_reports_problems_with_cells_and_messages():
    r = cairn.validate(cairn.Shape.from_file("shapes/adversarial/hole-one-cell.shape"))
    assert not r.valid
    assert r.problems[0]["kind"] == "hole"
    assert r.problems[0]["cells"] and isinstance(r.problems[0]["cells"][0], tuple)
    assert r.problems[0]["message"]
    assert "hole" in str(r)
    well_formed_pictures(r)
    w = cairn.validate(cairn.Shape.from_file("shapes/adversarial/marker-interior-1b.shape"),
                       algorithm="1B")
    assert w.valid and w.warnings


# ---- verify and replay ------------------------------------------------------------------------

@pytest.mark.parametrize("path", SMALL)
def test_verify_row_equals_the_cli(path):
    code, doc = cli("verify", path, "--rules", "row")
    r = cairn.verify(cairn.Shape.from_file(path), rules="row")
    same(r, doc)
    assert r.verdict == doc["verdict"]
    assert {"correct": 0, "counterexample": 1, "incomplete": 3}[r.verdict] == code
    assert (r.states, r.transitions) == (doc["states"], doc["transitions"])


@pytest.mark.parametrize("path", VALID_SMALL[::2])
@pytest.mark.parametrize("rules", ["physical", "alg1", "alg2-fixed"])
def test_verify_other_rule_sets_equals_the_cli(path, rules):
    code, doc = cli("verify", path, "--rules", rules)
    if code == 2:
        with pytest.raises(cairn.InputError) as e:
            cairn.verify(cairn.Shape.from_file(path), rules=rules)
        assert e.value.message == doc["error"]["message"]
        return
    same(cairn.verify(cairn.Shape.from_file(path), rules=rules), doc)


def test_verify_options_equal_the_cli():
    path = "shapes/default.shape"
    s = cairn.Shape.from_file(path)
    for args, kwargs in [
        (["--rules", "physical", "--explore-all"], dict(rules="physical", explore_all=True)),
        (["--rules", "row", "--max-states", "100"], dict(rules="row", max_states=100)),
        (["--rules", "alg1", "--variant", "1C"], dict(rules="alg1", variant="1C")),
        (["--rules", "row", "--marker", "1,0"], dict(rules="row", marker="1,0")),
        (["--rules", "row", "--symmetry"], dict(rules="row", symmetry=True)),
        (["--rules", "row", "--threads", "1", "--max-memory", "1G"],
         dict(rules="row", threads=1, max_memory="1G")),
        (["--rules", "row", "--engine", "induction"], dict(rules="row", engine="induction")),
    ]:
        code, doc = cli("verify", path, *args)
        same(cairn.verify(s, **kwargs), doc)


def test_a_symbolic_proof_counts_no_states_as_the_json_says():
    path = "shapes/default.shape"
    code, doc = cli("verify", path, "--rules", "row", "--engine", "induction")
    r = cairn.verify(cairn.Shape.from_file(path), rules="row", engine="induction")
    assert code == 0 and r.verdict == "correct"
    assert doc["states"] is None and r.states is None
    assert r.transitions == doc["transitions"]


def test_auto_gives_explicit_searchs_answer_as_the_cli_does(tmp_path, caplog):
    # The 16 x 16 square with two holes touching at a corner: explicit search, beside the
    # symbolic engines, finds the trapped site in ten steps long before BMC reaches them.
    import logging
    rows = ["".join("M" if (x, y) == (7, 7) else "." if (x, y) in ((7, 8), (8, 7)) else "#"
                    for x in range(16)) for y in range(15, -1, -1)]
    path = tmp_path / "two-holes.shape"
    path.write_text("\n".join(rows) + "\n")
    code, doc = cli("verify", path, "--rules", "row", "--max-memory", "2G")
    with caplog.at_level(logging.INFO, logger="cairn"):
        r = cairn.verify(cairn.Shape.from_file(str(path)), rules="row", max_memory="2G")
    assert code == 1 and doc["engine"] == "explicit"
    same(r, doc)
    assert any("auto: explicit search answered first" in rec.getMessage()
               for rec in caplog.records)


def test_auto_gives_the_directed_searchs_answer_as_the_cli_does():
    # The literal alg2's dead end on the 208-cell U lies 79 attachments deep: breadth-first
    # search and BMC do not get there, auto's directed search does, with a trace not shown to be
    # shortest.
    path = SHAPES / "real-size" / "u-20x20.shape"
    code, doc = cli("verify", path, "--rules", "alg2", "--max-memory", "2G", "--time-limit", "60")
    r = cairn.verify(cairn.Shape.from_file(str(path)), rules="alg2", max_memory="2G",
                     time_limit=60)
    assert code == 1 and doc["engine"] == "directed"
    assert doc["counterexample"]["shortest"] is False
    mine = r.to_dict()
    for d in (mine, doc):
        d["directed"].pop("seconds")
    same_doc = without_seconds(mine) == without_seconds(doc)
    assert same_doc, (mine, doc)


def test_the_engines_log_lines_go_to_the_cairn_logger(caplog, capfd):
    import logging
    shape = cairn.Shape.from_file("shapes/paper/square-20.shape")
    with caplog.at_level(logging.INFO, logger="cairn"):
        r = cairn.verify(shape, rules="row")
    assert r.verdict == "correct"
    assert any(rec.name == "cairn" and "induction round" in rec.getMessage()
               for rec in caplog.records)
    assert "induction round" not in capfd.readouterr().err


def test_max_memory_bounds_the_symbolic_engine_rather_than_choosing_explicit_search():
    # As on the command line: a 400-cell square under auto is proved symbolically within the cap.
    r = cairn.verify(cairn.Shape.from_file("shapes/paper/square-20.shape"), rules="row",
                     max_memory="2G")
    assert r.verdict == "correct" and r.states is None


def test_a_limit_ends_the_run_incomplete():
    r = cairn.verify(cairn.Shape.from_file("shapes/default.shape"), rules="row", max_states=100)
    assert r.verdict == "incomplete" and r.limit == "states"
    assert r.counterexample is None


def test_a_counterexample_has_its_trace_and_violation_and_replays():
    path = "shapes/default.shape"
    s = cairn.Shape.from_file(path)
    r = cairn.verify(s, rules="physical")
    assert r.verdict == "counterexample"
    cx = r.counterexample
    assert cx.violation in ("dead_end", "blocked", "trapped")
    assert cx.trace and all(isinstance(c, tuple) for c in cx.trace)
    assert cx.cells and cx.violations[0]["kind"] == cx.violation
    assert (0, 0) in cx.structure
    well_formed_pictures(r)
    assert 'class="cairn"' in r._repr_html_()

    replayed = cairn.replay(s, cx.trace, rules="physical")
    trace_text = " ".join(f"{x},{y}" for x, y in cx.trace)
    code, doc = cli("replay", path, "--rules", "physical", "--trace", trace_text)
    assert code == 1
    same(replayed, doc)
    assert replayed.refused is None and replayed.violations
    assert replayed.violations[0][0] == cx.violation
    well_formed_pictures(replayed)
    # The text form of a trace is accepted too, as the CLI takes it.
    same(cairn.replay(s, trace_text, rules="physical"), doc)


def test_a_refused_replay_equals_the_cli():
    path = "shapes/default.shape"
    code, doc = cli("replay", path, "--rules", "row", "--trace", "-2,3")
    r = cairn.replay(cairn.Shape.from_file(path), [(-2, 3)], rules="row")
    same(r, doc)
    assert code == 1 and r.refused == 1
    well_formed_pictures(r)


# Each bad option, named in InputError.file as the command names it (--rules); None: an error
# of the design's file.
BAD_CALLS = [
    (cairn.validate, dict(algorithm="3"), "--algorithm"),
    (cairn.validate, dict(robot_width=0), "--robot-width"),
    (cairn.verify, dict(rules="nonsense"), "--rules"),
    (cairn.verify, dict(rules="row", engine="magic"), "--engine"),
    (cairn.verify, dict(rules="row", variant="1A"), "--variant"),
    (cairn.verify, dict(rules="row", marker="9,9"), None),
    (cairn.verify, dict(rules="row", marker="9"), "--marker"),
    (cairn.verify, dict(rules="row", threads=100000), "--threads"),
    (cairn.verify, dict(rules="row", engine="pdr", symmetry=True), "--symmetry"),
    (cairn.replay, dict(trace="0,0", rules="row"), "--trace"),  # the marker is no step
    (cairn.replay, dict(trace="1,x", rules="row"), "--trace"),
    (cairn.simulate, dict(algorithm="9"), "--algorithm"),
    (cairn.simulate, dict(robots=0), "--robots"),
    (cairn.simulate, dict(collisions="bump"), "--collisions"),
    (cairn.simulate, dict(drop_rate=2), "--drop-rate"),
    (cairn.simulate, dict(miscount_rate=-0.1), "--miscount-rate"),
    (cairn.plan, dict(robots=0), "--robots"),
    (cairn.plan, dict(rules="nonsense"), "--rules"),
]


@pytest.mark.parametrize("function,kwargs,option", BAD_CALLS)
def test_bad_options_raise_input_error(function, kwargs, option):
    with pytest.raises(cairn.InputError) as e:
        function(cairn.Shape.from_file("shapes/default.shape"), **kwargs)
    assert e.value.file == (option or "shapes/default.shape")
    assert e.value.message


def test_the_explicit_verifier_s_cell_limit_is_the_cli_s():
    bar = cairn.Shape.from_cells([(x, 0) for x in range(600)], marker=(0, 0))
    with pytest.raises(cairn.InputError, match="at most 512"):
        cairn.verify(bar, rules="row", engine="explicit")


# ---- simulate ----------------------------------------------------------------------------------

@pytest.mark.parametrize("path", VALID_SMALL[::4])
@pytest.mark.parametrize("algorithm", ["1B", "2"])
def test_simulate_equals_the_cli(path, algorithm):
    code, doc = cli("simulate", path, "--algorithm", algorithm, "--robots", "4", "--runs", "2",
                    "--seed", "7")
    s = cairn.Shape.from_file(path)
    if code == 1 and "runs" not in doc:
        with pytest.raises(cairn.DesignError) as e:
            cairn.simulate(s, algorithm=algorithm, robots=4, runs=2, seed=7)
        same(e.value.validation, doc)
        return
    r = cairn.simulate(s, algorithm=algorithm, robots=4, runs=2, seed=7)
    same(r, doc)
    assert r.complete == (code == 0)
    assert [run["seed"] for run in r.runs] == [7, 8]


def test_simulate_defaults_and_options_equal_the_cli():
    path = "shapes/default.shape"
    s = cairn.Shape.from_file(path)
    _, doc = cli("simulate", path, "--algorithm", "2")
    r = cairn.simulate(s)
    same(r, doc)
    well_formed_pictures(r)
    assert 'class="robot"' in r._repr_svg_() or 'class="block"' in r._repr_svg_()
    _, doc = cli("simulate", path, "--algorithm", "1A", "--collisions", "wait", "--robots", "3",
                 "--travel-ticks", "3", "--max-ticks", "50")
    same(cairn.simulate(s, algorithm="1A", collisions="wait", robots=3, travel_ticks=3,
                        max_ticks=50), doc)
    _, doc = cli("simulate", path, "--algorithm", "2", "--alg2-literal", "--drop-on-robot")
    same(cairn.simulate(s, algorithm="2", alg2_literal=True, drop_on_robot=True), doc)
    _, doc = cli("simulate", path, "--algorithm", "1B", "--ties", "first", "--robots", "4")
    assert doc["collisions"].endswith(", first-wins")
    same(cairn.simulate(s, algorithm="1B", ties="first", robots=4), doc)
    _, doc = cli("simulate", path, "--algorithm", "1B", "--miscount-rate", "0.05", "--drop-rate",
                 "0.1", "--robot-loss", "2@30", "--runs", "3")
    same(cairn.simulate(s, algorithm="1B", miscount_rate=0.05, drop_rate=0.1, robot_loss=2,
                        robot_loss_tick=30, runs=3), doc)
    _, doc = cli("simulate", path, "--algorithm", "1B", "--robot-loss", "3")
    same(cairn.simulate(s, algorithm="1B", robot_loss=3), doc)


def test_simulate_an_invalid_design_raises_design_error_unless_forced():
    path = "shapes/adversarial/hole-one-cell.shape"
    s = cairn.Shape.from_file(path)
    with pytest.raises(cairn.DesignError) as e:
        cairn.simulate(s, algorithm="2")
    assert not e.value.validation.valid
    _, doc = cli("simulate", path, "--algorithm", "2", "--force")
    same(cairn.simulate(s, algorithm="2", force=True), doc)


# ---- plan --------------------------------------------------------------------------------------

@pytest.mark.parametrize("path,robots", [("shapes/default.shape", 2), ("shapes/paper/square-03.shape", 1),
                                         ("shapes/adversarial/plus-cross.shape", 3)])
def test_plan_equals_the_cli(path, robots):
    code, doc = cli("plan", path, "--robots", robots)
    r = cairn.plan(cairn.Shape.from_file(path), robots=robots)
    same(r, doc)
    assert r.ok == (code == 0)
    assert len(r.rounds) == doc["rounds"]
    well_formed_pictures(r)


def test_plan_options_equal_the_cli():
    path = "shapes/default.shape"
    _, doc = cli("plan", path, "--rules", "physical", "--robots", "2", "--seed", "3",
                 "--max-states", "1000", "--marker", "1,0")
    same(cairn.plan(cairn.Shape.from_file(path), rules="physical", robots=2, seed=3,
                    max_states=1000, marker="1,0"), doc)


def test_version_is_the_cli_s():
    import subprocess
    from conftest import BINARY
    assert subprocess.run([BINARY, "--version"], capture_output=True, text=True).stdout.strip() \
        == "cairn " + cairn.__version__


# ---- sweep -------------------------------------------------------------------------------------

@pytest.mark.parametrize("args,kwargs", [
    (["--max-cells", "5", "--rules", "row"], dict(max_cells=5)),
    (["--max-cells", "6", "--min-cells", "4", "--rules", "row,physical"],
     dict(max_cells=6, min_cells=4, rules="row,physical")),
    (["--max-cells", "5", "--rules", "alg1", "--variant", "1C", "--holes"],
     dict(max_cells=5, rules=["alg1"], variant="1C", holes=True)),
])
def test_sweep_equals_the_cli(args, kwargs):
    code, doc = cli("sweep", *args)
    r = cairn.sweep(**kwargs)
    same(r, doc)
    assert r.complete and r.limit is None
    assert str(r).strip()
    if r._repr_svg_() is not None:
        well_formed_pictures(r)


def test_sweep_failures_are_drawn_and_bad_options_refused():
    r = cairn.sweep(max_cells=6, min_cells=6, rules="physical")
    assert any(size["first_failure"] for size in r.to_dict()["sizes"])
    well_formed_pictures(r)
    for kwargs, option in [(dict(max_cells=0), "--max-cells"),
                           (dict(max_cells=4, min_cells=5), "--min-cells"),
                           (dict(max_cells=4, rules="row,row"), "--rules"),
                           (dict(max_cells=4, variant="1A"), "--variant")]:
        with pytest.raises(cairn.InputError) as e:
            cairn.sweep(**kwargs)
        assert e.value.file == option


# ---- verify --all-markers ----------------------------------------------------------------------

@pytest.mark.parametrize("path,rules", [("shapes/default.shape", "row"),
                                        ("shapes/default.shape", "physical"),
                                        ("shapes/adversarial/plus-cross.shape", "alg1"),
                                        ("shapes/paper/square-03.shape", "alg2-fixed")])
def test_verify_all_markers_equals_the_cli(path, rules):
    code, doc = cli("verify", path, "--rules", rules, "--all-markers")
    r = cairn.verify(cairn.Shape.from_file(path), rules=rules, all_markers=True)
    same(r, doc)
    assert r.verdict == doc["verdict"]
    assert [list(m) for m, _ in r.markers] == [m["marker"] for m in doc["markers"]]
    assert [v for _, v in r.markers] == [m["verdict"] for m in doc["markers"]]
    well_formed_pictures(r)


def test_all_markers_refuses_a_marker():
    with pytest.raises(cairn.InputError) as e:
        cairn.verify(cairn.Shape.from_file("shapes/default.shape"), all_markers=True, marker="1,0")
    assert e.value.file == "--marker"
