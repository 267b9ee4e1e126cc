"""What every test of the Python module shares: the CLI binary of the same build, the shape
library, and the comparison of documents without their timings (tests/JsonMasks.h)."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("CAIRN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("CAIRN_BINARY", str(SOURCE_DIR / "build" / "cairn"))
SHAPES = SOURCE_DIR / "shapes"


def without_seconds(doc):
    """The document with every field named *_seconds removed, at any depth (tests/JsonMasks.h)."""
    if isinstance(doc, dict):
        return {k: without_seconds(v) for k, v in doc.items() if not k.endswith("_seconds")}
    if isinstance(doc, list):
        return [without_seconds(v) for v in doc]
    return doc


def cli(*args):
    """Runs the cairn binary with --json; returns (exit code, document)."""
    proc = subprocess.run([BINARY, *map(str, args), "--json"], capture_output=True, text=True,
                          timeout=120)
    assert proc.stdout, f"cairn {' '.join(map(str, args))} printed nothing: {proc.stderr}"
    return proc.returncode, json.loads(proc.stdout)


def expect_header(path):
    """The `; expect:` comment of a library shape ("valid", "invalid", ...)."""
    for line in pathlib.Path(path).read_text(errors="replace").splitlines():
        if line.startswith("; expect:"):
            return line.split(":", 1)[1].strip()
    return ""


def library(max_cells, valid_only=True):
    """Library shapes (shapes/, invalid-input excluded) with at most max_cells cells, by path."""
    import cairn

    out = []
    for path in sorted(SHAPES.rglob("*.shape")):
        if "invalid-input" in path.parts:
            continue
        if valid_only and expect_header(path) != "valid":
            continue
        shape = cairn.Shape.from_file(str(path))
        if len(shape) <= max_cells:
            out.append(str(path.relative_to(SOURCE_DIR)))
    return out


@pytest.fixture(autouse=True)
def in_source_dir(monkeypatch):
    """Paths are given relative to the source folder, as a user in the checkout would type them."""
    monkeypatch.chdir(SOURCE_DIR)
