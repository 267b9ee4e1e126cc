#!/usr/bin/env python3
"""Validate a design, prove a rule set on it, find the naive rule set's shortest counterexample
and plan a build for two robots; the pictures go to a folder as SVG files.

    PYTHONPATH=build/python python3 examples/verify_design.py shapes/default.shape out/

Exit 0 when the design is valid, `row` is proved and the plan holds; 1 otherwise.
"""

import pathlib
import sys

import cairn


def main(path="shapes/default.shape", out="cairn-example"):
    folder = pathlib.Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        shape = cairn.Shape.from_file(path)
    except cairn.InputError as e:
        print(f"{e.file}:{e.line or 0}:{e.column or 0}: {e.message}", file=sys.stderr)
        return 2

    validation = cairn.validate(shape)
    print(f"{path}: {len(shape)} cells, {'valid' if validation.valid else 'not valid'}")
    for p in validation.problems:
        print(f"  {p['kind']}: {p['message']}")
    (folder / "design.svg").write_text(validation._repr_svg_())

    proof = cairn.verify(shape, rules="row")
    print(f"row: {proof.verdict} ({proof.states} states, {proof.transitions} transitions)")

    naive = cairn.verify(shape, rules="physical")
    print(f"physical: {naive.verdict}")
    if naive.counterexample:
        cx = naive.counterexample
        print(f"  {cx.violation} after {len(cx.trace)} attachments: {cx.trace}")
        (folder / "counterexample.svg").write_text(naive._repr_svg_())

    plan = cairn.plan(shape, robots=2)
    doc = plan.to_dict()
    print(f"plan: {doc['rounds']} rounds for 2 robots, every drop planned: {plan.ok}")
    (folder / "plan.svg").write_text(plan._repr_svg_())
    print(f"pictures in {folder}/")
    return 0 if validation.valid and proof.verdict == "correct" and plan.ok else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
