"""The summary.json contract (docs/summary-json.md): what write_summary writes passes,
each kind of bad summary is caught with the key named, and the CLI's exit status."""
from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
from pipeline.core.contract import check_summary, find_summaries, main
from pipeline.core.summary import Headline, write_summary


def _write_good(folder):
    rows = [Headline("cycle time per fruit", "s", 7.59, 7.8, "timed segments", tolerance=0.5,
                     tolerance_reason="half a second: the paper rounds its timing", primary=True, rank=1),
            Headline("workspace span x", "m", 1.2, 1.5, "another reading", tolerance=0.1,
                     tolerance_reason="10 cm, the paper's figure resolution"),
            Headline("peak torque ratio", "-", None, 0.62, "beyond the paper"),
            Headline("reachability", "%", 89.98, 97.9, "no tolerance stated yet")]
    return write_summary(folder / "demo" / "summary.json", study="demo", config_name="smoke", seed=7,
                         runtime_s=1.5, headline=rows, details={"n": 3}, assumptions=["base 0.9 m high"],
                         method="A demonstration study.", alerts=["one check failed"])


@pytest.fixture
def good(tmp_path):
    data = _write_good(tmp_path)
    return tmp_path / "demo" / "summary.json", data


def test_what_write_summary_writes_keeps_the_contract(good):
    path, data = good
    assert check_summary(path) == []
    verdicts = [r.get("verdict") for r in data["headline"]]
    assert verdicts == ["agrees", "differs", "beyond", None]


def _broken(path, data, change):
    bad = copy.deepcopy(data)
    change(bad)
    path.write_text(json.dumps(bad))
    return check_summary(path)


def _set(*keys, value):
    def change(d):
        for k in keys[:-1]:
            d = d[k]
        d[keys[-1]] = value
    return change


def _drop(*keys):
    def change(d):
        for k in keys[:-1]:
            d = d[k]
        del d[keys[-1]]
    return change


CASES = {
    "missing top key": (_drop("versions"), "missing 'versions'"),
    "seed not an integer": (_set("seed", value=7.0), "'seed' must be int"),
    "seed a bool": (_set("seed", value=True), "'seed' must be int"),
    "negative seed": (_set("seed", value=-1), "'seed' must be >= 0"),
    "negative runtime": (_set("runtime_s", value=-3), "'runtime_s' must be a finite number >= 0"),
    "unknown top key": (_set("extra", value=1), "unknown top-level key 'extra'"),
    "study not its folder": (_set("study", value="other"), "differs from its folder"),
    "empty run name": (_set("config", value=""), "'config' (the run name) is empty"),
    "empty headline": (_set("headline", value=[]), "'headline' is empty"),
    "row not an object": (_set("headline", 0, value="7.59 s"), "headline[0] must be an object"),
    "row missing note": (_drop("headline", 0, "note"), "headline[0]: missing 'note'"),
    "row unknown key": (_set("headline", 0, "sigma", value=1), "headline[0]: unknown key 'sigma'"),
    "unit not a string": (_set("headline", 0, "unit", value=None), "headline[0].unit must be a string"),
    "ours missing": (_drop("headline", 0, "ours"), "headline[0]: missing 'ours'"),
    "ours null": (_set("headline", 2, "ours", value=None), "headline[2].ours must be a finite number"),
    "paper a string": (_set("headline", 0, "paper", value="7.59"), "headline[0].paper must be a finite number"),
    "negative tolerance": (_set("headline", 0, "tolerance", value=-0.5), "headline[0].tolerance must be a number >= 0"),
    "tolerance without reason": (_drop("headline", 0, "tolerance_reason"), "needs its tolerance_reason"),
    "tolerance without verdict": (_drop("headline", 0, "verdict"), "a row with a tolerance needs its verdict"),
    "unknown verdict": (_set("headline", 0, "verdict", value="close"), "headline[0].verdict must be one of"),
    "verdict contradicts numbers": (_set("headline", 1, "verdict", value="agrees"), "contradicts |ours - paper|"),
    "agrees claimed without tolerance": (_set("headline", 3, "verdict", value="agrees"), "carries 'tolerance'"),
    "beyond with a paper value": (_set("headline", 2, "paper", value=1.0), "'beyond' is for rows without a published"),
    "paper null, verdict agrees": (_set("headline", 0, "paper", value=None), "'agrees' needs a published value"),
    "no published value, no verdict": (_drop("headline", 2, "verdict"), "has the verdict 'beyond'"),
    "method missing": (_drop("details", "method"), "details.method must be a non-empty string"),
    "alerts not a list": (_set("details", "alerts", value="failed"), "details.alerts must be a non-empty list"),
    "assumption not a string": (_set("assumptions", value=[3]), "assumptions[0] must be a non-empty string"),
    "version not a string": (_set("versions", "casadi", value=3.8), "versions.casadi must be a version string"),
    "primary missing": (_drop("headline", 1, "primary"), "headline[1]: missing 'primary'"),
    "primary not a bool": (_set("headline", 1, "primary", value=1), "headline[1].primary must be true or false"),
    "no primary row": (_set("headline", 0, "primary", value=False), "no headline row is primary"),
    "rank on a row that is not primary": (_set("headline", 1, "rank", value=2), "a rank is only for a primary row"),
    "rank not a positive integer": (_set("headline", 0, "rank", value=0), "headline[0].rank must be an integer >= 1"),
    "exact tolerance wider than the printed digit": (
        lambda d: d["headline"][0].update(tolerance_reason="exact: the paper's arithmetic", tolerance=0.4),
        "an 'exact' tolerance is at most half a unit"),
}


def test_primary_rows_ranked_in_the_order_of_the_prefixes():
    from pipeline.core.summary import with_primary

    rows = [Headline("Eq. 15 coefficient a, reading x", "-", None, 1.0, ""),
            Headline("Eq. 15 coefficient a", "-", None, 2.0, ""),
            Headline("reach of the design", "%", None, 3.0, ""),
            Headline("reach of the start", "%", None, 4.0, "")]
    out = with_primary(rows, ("reach of", "Eq. 15 coefficient a$"))
    assert [(h.primary, h.rank) for h in out] == [(False, None), (True, 3), (True, 1), (True, 2)]
    with pytest.raises(ValueError, match="matching no headline row"):
        with_primary(rows, ("sigma",))


def test_printed_tolerances_say_exact():
    from pipeline.core.summary import is_exact, with_tolerances

    row = with_tolerances([Headline("L stated in the text", "mm", 403.3507, 403.35, "")],
                          {"L stated": ("printed", "the paper's sum")})[0].as_dict()
    assert row["tolerance"] == pytest.approx(5e-5) and is_exact(row)


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_kind_of_bad_summary_is_caught(good, case):
    path, data = good
    change, expected = CASES[case]
    problems = _broken(path, data, change)
    assert any(expected in p for p in problems), problems
    assert all(p.startswith(str(path)) for p in problems)


def test_unreadable_and_non_object_files(tmp_path):
    f = tmp_path / "x" / "summary.json"
    f.parent.mkdir()
    f.write_text("{not json")
    assert "not readable JSON" in check_summary(f)[0]
    f.write_text('{"seed": NaN}')
    assert "NaN is not JSON" in check_summary(f)[0]
    f.write_text("[1, 2]")
    assert check_summary(f) == [f"{f}: the top level must be an object"]


def test_cli_exit_status(tmp_path, capsys):
    assert main([str(tmp_path)]) == 2
    _write_good(tmp_path)
    (tmp_path / "_build").mkdir()
    (tmp_path / "_build" / "summary.json").write_text("{}")   # build caches are not summaries
    assert find_summaries(tmp_path) == [tmp_path / "demo" / "summary.json"]
    assert main([str(tmp_path)]) == 0
    (tmp_path / "demo" / "summary.json").write_text("{}")
    assert main([str(tmp_path)]) == 1
    assert "missing 'study'" in capsys.readouterr().out
    # and as a module, as .ci/run calls it
    r = subprocess.run([sys.executable, "-m", "pipeline.core.contract", str(tmp_path)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 1 and "1 summaries" in r.stdout
