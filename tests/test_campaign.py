"""The fault-injection campaign on a Dask LocalCluster: deterministic, failures recorded, the
summary agrees with the rows, and a campaign resumes where it stopped. Short flights (fault in
[3, 5] s, 4 s after it) keep this under a minute."""
import csv

import pytest

from campaign import run_campaign, wilson

KW = dict(window=(3.0, 5.0), after=4.0, workers=2, progress=False)


def rows(path):
    with open(path / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def twice(tmp_path_factory):
    a, b = tmp_path_factory.mktemp("a"), tmp_path_factory.mktemp("b")
    sa = run_campaign(20, 7, a, inject_failure=[5], **KW)
    sb = run_campaign(20, 7, b, inject_failure=[5], **KW)
    return a, b, sa, sb


def test_same_seed_same_cases_same_results(twice):
    a, b, sa, sb = twice
    assert rows(a) == rows(b)
    assert sa == sb


def test_a_run_forced_to_fail_is_reported_and_the_rest_complete(twice):
    a, _, s, _ = twice
    r = rows(a)
    assert len(r) == 20 and [int(x["id"]) for x in r] == list(range(20))
    bad = [x for x in r if x["status"] != "ok"]
    assert [int(x["id"]) for x in bad] == [5]
    assert "not finite" in bad[0]["error"] and "fmi2SetReal" in bad[0]["error"]
    assert s["completed"] == 19 and s["failed_runs"] == 1


def test_the_summary_matches_the_rows(twice):
    a, _, s, _ = twice
    ok = [x for x in rows(a) if x["status"] == "ok"]
    k = sum(int(x["survived"]) for x in ok)
    assert s["survival"]["n"] == len(ok) and s["survival"]["survived"] == k
    assert s["survival"]["rate"] == pytest.approx(k / len(ok))
    lo, hi = s["survival"]["ci95"]
    assert (lo, hi) == pytest.approx(wilson(k, len(ok))[1:])
    assert sum(v["n"] for v in s["per_rotor"].values()) == len(ok)
    assert sum(v["n"] for v in s["per_fmax_x_hover"].values()) == len(ok)
    assert sum(v["n"] for v in s["per_loss"].values()) == len(ok)
    fa = sum(int(x["false_alarm"]) for x in ok) / len(ok)
    assert s["false_alarm_rate"] == pytest.approx(fa)
    assert (a / "campaign.png").exists() and (a / "summary.md").read_text().startswith("runs: 20")


def test_a_campaign_resumes_without_rerunning(twice, tmp_path):
    a, _, _, _ = twice
    first = rows(a)
    s = run_campaign(24, 7, a, inject_failure=[5], **KW)
    r = rows(a)
    assert len(r) == 24 and r[:20] == first
    assert s["runs"] == 24


def test_wilson_interval():
    p, lo, hi = wilson(95, 100)
    assert p == 0.95 and 0.888 < lo < 0.889 and 0.978 < hi < 0.979  # the textbook interval [0.888, 0.978]
