"""The examples' --json output against its documented schema (docs/output.md, "JSON output of the
examples"): the tables there are parsed, the programs run on tiny scenes with each option that adds
keys, and every printed key must be documented, every key documented as "always" must be printed,
and every value must have the documented type. The docs cannot drift from the programs."""
import json
import pathlib
import re
import subprocess

import pytest

from conftest import example

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "output.md"
STRESS_KEYS = {"xx", "yy", "zz", "xy", "xz", "yz"}


def schema():
    """{program: {key: (type, when)}} from the tables of docs/output.md."""
    text = DOC.read_text()
    out, current = {}, None
    for line in text.splitlines():
        m = re.match(r"^### `(\w+) --json`", line)
        if m:
            current = out.setdefault(m.group(1), {})
            continue
        if line.startswith("## ") or line.startswith("### "):
            current = None
            continue
        m = re.match(r"^\| `(\w+)` \| ([^|]+?) \| ([^|]+?) \|", line.replace("\\|", "/"))
        if current is not None and m:
            current[m.group(1)] = (m.group(2).strip(), m.group(3).strip())
    return out


def type_ok(kind, v):
    number = isinstance(v, (int, float)) and not isinstance(v, bool)
    if kind == "integer":
        return isinstance(v, int) and not isinstance(v, bool)
    if kind == "number":
        return number
    if kind == "number/null":
        return number or v is None
    if kind == "string":
        return isinstance(v, str)
    if kind == "stress":
        return isinstance(v, dict) and set(v) == STRESS_KEYS and all(
            isinstance(x, (int, float)) or x is None for x in v.values())
    if kind == "object":
        return isinstance(v, dict)
    if kind == "array":
        return isinstance(v, list)
    raise AssertionError(f"docs/output.md: unknown type '{kind}'")


RUNS = {
    "binary_collision": [[], ["--vt", "1"], ["--contact", "jkr", "--adhesion", "10"],
                         ["--contact", "rolling", "--spin", "3"], ["--contact", "hertz-mindlin", "--vt", "1"]],
    "homogeneous_shear": [[], ["--pressure", "50"], ["--oscillate", "0.1:6"]],
    "couette_slice": [[], ["--closed", "--nu0", "0.58"]],
}
TINY = {
    "binary_collision": [],
    "homogeneous_shear": ["--box", "4", "--strain", "0.2", "--warmup", "0.1"],
    "couette_slice": ["--box", "5", "--warmup", "0.05", "--time", "0.1"],
}


def test_every_program_has_a_table():
    s = schema()
    for prog in RUNS:
        assert prog in s and len(s[prog]) > 5, f"docs/output.md has no schema table for {prog}"


@pytest.mark.parametrize("prog", sorted(RUNS))
def test_output_matches_the_documented_schema(examples_dir, prog):
    table = schema()[prog]
    exe = example(examples_dir, prog)
    seen = set()
    for extra in RUNS[prog]:
        cmd = [str(exe), *TINY[prog], *extra, "--json"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, f"{' '.join(cmd)}: {p.stderr[-300:]}"
        out = json.loads(p.stdout)
        undocumented = [k for k in out if k not in table]
        assert not undocumented, f"{' '.join(cmd)} prints keys docs/output.md does not list: {undocumented}"
        for key, (kind, when) in table.items():
            if when == "always":
                assert key in out, f"{' '.join(cmd)}: '{key}' is documented as always present"
        for key, v in out.items():
            assert type_ok(table[key][0], v), f"{' '.join(cmd)}: '{key}' = {v!r} is not of type {table[key][0]}"
        seen.update(out)
    # every documented key appears in at least one of the runs: the runs cover the options
    assert set(table) <= seen, f"documented but never printed by these runs: {sorted(set(table) - seen)}"
