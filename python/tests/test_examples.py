"""The README's "From Python" example runs as written and prints what its comments say, and the
script of examples/ runs."""

import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

from conftest import SOURCE_DIR


def env():
    """This environment, with PYTHONPATH made absolute: the children run in other folders."""
    e = dict(os.environ)
    paths = os.environ.get("PYTHONPATH", "").split(os.pathsep)
    e["PYTHONPATH"] = os.pathsep.join(os.path.abspath(p) for p in paths if p)
    return e


def readme_example():
    text = (SOURCE_DIR / "README.md").read_text()
    section = text[text.index("\n## From Python\n"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_example_runs_and_prints_what_it_says(tmp_path):
    code = readme_example()
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env(),
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    expected = [line.split("#", 1)[1].strip() for line in code.splitlines()
                if line.startswith("print(") and "#" in line]
    printed = proc.stdout.splitlines()
    assert len(printed) == len(expected)
    for got, want in zip(printed, expected):
        assert got.startswith(want), (got, want)


def test_the_example_script_runs(tmp_path):
    out = tmp_path / "pictures"
    proc = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "verify_design.py"),
                           "shapes/default.shape", str(out)], cwd=SOURCE_DIR, env=env(),
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "row: correct" in proc.stdout and "physical: counterexample" in proc.stdout
    for name in ("design.svg", "counterexample.svg", "plan.svg"):
        assert ET.parse(out / name).getroot().tag.endswith("svg")
    bad = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "verify_design.py"),
                          "shapes/none.shape", str(out)], cwd=SOURCE_DIR, env=env(),
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "shapes/none.shape" in bad.stderr
