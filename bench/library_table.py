#!/usr/bin/env python3
"""Every valid design of the shape library under every rule set: the README's library table.

For each design of shapes/ that `cairn validate` accepts (shapes/invalid-input/ left out) and each
rule set (row; alg1 1A where `validate --algorithm 1A` accepts the design, i.e. it has an outward
`marker-edge`; alg1 1B and 1C; alg2-fixed; alg2; physical; adjacent) it runs

    cairn verify DESIGN --rules R [--variant V] --json --certificate CERT --time-limit T

with the default engine (`auto`; where verify refuses --certificate, because the rule set has no
circuit encoding, the same command without it), and on a proof that wrote a certificate

    cairn check-certificate DESIGN --rules R CERT --time-limit T

and prints a Markdown table: design, cells, rule set, verdict, engine, seconds (of verify, wall),
certificate checked (yes, no with the reason, or a dash where the proof wrote none: explicit search
proves without an invariant); then a summary per rule set (verdicts, certificates checked of those
written). Progress goes to stderr, the table to stdout (or --out).

Run time: one verify per (design, rule set) pair, about 750 for the library; most finish in well
under a second, but every pair that no engine decides costs the whole --time-limit (and a proof's
check up to that again). With the default 60 s that is a few hours on two cores; --time-limit 5
takes about half an hour. The total is printed under the table. --jobs runs pairs side by side
(each verify uses --threads 1 then).

    python3 bench/library_table.py [--cairn build/cairn] [--time-limit 60] [--jobs 1]
                                   [--max-memory 4G] [--out table.md] [DESIGN ...]
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# (column text, verify arguments, needs 1A's marker check)
RULE_SETS = [
    ("row", ["--rules", "row"], False),
    ("alg1 1A", ["--rules", "alg1", "--variant", "1A"], True),
    ("alg1 1B", ["--rules", "alg1", "--variant", "1B"], False),
    ("alg1 1C", ["--rules", "alg1", "--variant", "1C"], False),
    ("alg2-fixed", ["--rules", "alg2-fixed"], False),
    ("alg2", ["--rules", "alg2"], False),
    ("physical", ["--rules", "physical"], False),
    ("adjacent", ["--rules", "adjacent"], False),
]


def run(command, timeout):
    """(exit code, stdout, stderr, wall seconds) of `command`; a run that overstays its own time
    limit by far is killed (exit None)."""
    start = time.monotonic()
    try:
        p = subprocess.run(command, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
        return p.returncode, p.stdout, p.stderr, time.monotonic() - start
    except subprocess.TimeoutExpired as e:
        return None, e.stdout or "", e.stderr or "", time.monotonic() - start


def validate(cairn, design, algorithm=None):
    command = [cairn, "validate", str(design), "--json"]
    if algorithm:
        command += ["--algorithm", algorithm]
    code, out, err, _ = run(command, 120)
    if code not in (0, 1):
        raise SystemExit(f"validate {design}: exit {code}: {err.strip()}")
    return json.loads(out)


def library(cairn, designs):
    """The valid designs: (path, cells, 1A applies)."""
    if not designs:
        designs = sorted(p for p in (ROOT / "shapes").rglob("*.shape")
                         if "invalid-input" not in p.parts)
    out = []
    for d in designs:
        # Relative to the source tree (the commands run there), so messages name short paths.
        d = Path(d).resolve()
        d = d.relative_to(ROOT) if d.is_relative_to(ROOT) else d
        doc = validate(cairn, d)
        if doc["valid"]:
            out.append((Path(d), doc["cells"], validate(cairn, d, "1A")["valid"]))
    return out


def verdict_text(doc):
    v = doc.get("verdict", "?")
    if v == "counterexample" and doc.get("counterexample"):
        c = doc["counterexample"]
        return f"counterexample ({c['kind']}, {len(c['trace'])} steps)"
    if v == "incomplete":
        return f"incomplete ({doc.get('limit')})"
    return v


def one(cairn, design, rules_args, time_limit, max_memory, threads, cert_flags):
    """The table row's cells after the design's: verdict, engine, seconds, certificate."""
    with tempfile.TemporaryDirectory(prefix="cairn-table-") as tmp:
        cert = os.path.join(tmp, "proof.cert")
        command = [cairn, "verify", str(design), *rules_args, "--json", "--certificate", cert,
                   "--time-limit", str(time_limit), "--max-memory", max_memory]
        if threads:
            command += ["--threads", str(threads)]
        code, out, err, seconds = run(command, 3 * time_limit + 60)
        if code == 2:
            # --certificate asks for a symbolic proof; a rule set without a circuit encoding is
            # refused then (alg1 today), so it is verified as without the option.
            command.remove("--certificate")
            command.remove(cert)
            code, out, err, seconds = run(command, 3 * time_limit + 60)
        if code is None:
            return "killed (overstayed its time limit)", "—", seconds, "—"
        if code == 2:
            message = err.strip().splitlines()[-1] if err.strip() else "input error"
            return f"refused: {message}", "—", seconds, "—"
        try:
            doc = json.loads(out)
        except json.JSONDecodeError:
            return f"exit {code}, no JSON", "—", seconds, "—"
        checked = "—"
        if doc.get("verdict") == "correct" and os.path.exists(cert):
            check = [cairn, "check-certificate", str(design), *cert_flags(rules_args), cert,
                     "--time-limit", str(time_limit)]
            c, _, cerr, _ = run(check, 3 * time_limit + 60)
            if c == 0:
                checked = "yes"
            elif c == 3:
                checked = "no (time limit)"
            else:
                line = cerr.strip().splitlines()[-1] if cerr.strip() else f"exit {c}"
                checked = f"no: {line}"
        return verdict_text(doc), doc.get("engine") or "—", seconds, checked


def certificate_flags(cairn):
    """check-certificate's arguments for a verify's rule set: --variant only where it takes one."""
    _, out, err, _ = run([cairn, "check-certificate", "--help"], 60)
    takes_variant = "--variant" in out + err

    def flags(rules_args):
        args = list(rules_args)
        if not takes_variant and "--variant" in args:
            i = args.index("--variant")
            del args[i:i + 2]
        return args

    return flags


def summary(pairs, rows):
    """Per rule set: how many designs got each verdict, and how many proofs' certificates
    checked."""
    out = ["| rule set | designs | correct | counterexample | incomplete | other | certificates checked |",
           "|---|---|---|---|---|---|---|"]
    for name, _, _ in RULE_SETS:
        mine = [r for (_, _, n, _), r in zip(pairs, rows) if n == name]
        count = {k: sum(1 for r in mine if r[0].startswith(k))
                 for k in ("correct", "counterexample", "incomplete")}
        other = len(mine) - sum(count.values())
        written = [r for r in mine if r[3] != "—"]
        checked = sum(1 for r in written if r[3] == "yes")
        out.append(f"| {name} | {len(mine)} | {count['correct']} | {count['counterexample']} | "
                   f"{count['incomplete']} | {other} | {checked} of {len(written)} |")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("designs", nargs="*", help="shape files (default: the whole library)")
    ap.add_argument("--cairn", default=str(ROOT / "build" / "cairn"))
    ap.add_argument("--time-limit", type=float, default=60.0,
                    help="seconds per verify and per check-certificate (default 60)")
    ap.add_argument("--jobs", type=int, default=1, help="runs side by side (default 1)")
    ap.add_argument("--max-memory", default="4G", help="per verify (default 4G)")
    ap.add_argument("--out", help="write the table here instead of stdout")
    a = ap.parse_args()
    if os.sep in a.cairn:
        a.cairn = str(Path(a.cairn).resolve())  # the commands run in the source tree

    start = time.monotonic()
    load = os.getloadavg()[0]
    designs = library(a.cairn, a.designs)
    flags = certificate_flags(a.cairn)
    pairs = [(d, cells, name, args) for d, cells, has1a in designs
             for name, args, needs1a in RULE_SETS if has1a or not needs1a]
    print(f"{len(designs)} valid designs, {len(pairs)} runs, --time-limit {a.time_limit:g}",
          file=sys.stderr)
    threads = 1 if a.jobs > 1 else 0
    rows = [None] * len(pairs)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {pool.submit(one, a.cairn, d, args, a.time_limit, a.max_memory, threads,
                               flags): i for i, (d, _, _, args) in enumerate(pairs)}
        for done, f in enumerate(concurrent.futures.as_completed(futures), 1):
            i = futures[f]
            rows[i] = f.result()
            d, cells, name, _ = pairs[i]
            print(f"[{done}/{len(pairs)}] {d} {name}: {rows[i][0]}, {rows[i][2]:.2f} s",
                  file=sys.stderr)
    total = time.monotonic() - start

    lines = ["| design | cells | rule set | verdict | engine | seconds | certificate checked |",
             "|---|---|---|---|---|---|---|"]
    for (d, cells, name, _), (verdict, engine, seconds, checked) in zip(pairs, rows):
        verdict, checked = verdict.replace("|", "\\|"), checked.replace("|", "\\|")
        lines.append(f"| `{d}` | {cells} | {name} | {verdict} | {engine} | {seconds:.2f} | "
                     f"{checked} |")
    lines.append("")
    lines += summary(pairs, rows)
    lines.append("")
    lines.append(f"{len(pairs)} runs of {len(designs)} designs, `--time-limit {a.time_limit:g}`, "
                 f"{a.jobs} at a time: {total / 60:.1f} min in all; load average "
                 f"{load:.1f} at the start, {os.getloadavg()[0]:.1f} at the end.")
    text = "\n".join(lines) + "\n"
    if a.out:
        Path(a.out).write_text(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
