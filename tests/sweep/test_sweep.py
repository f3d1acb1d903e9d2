"""cpgflow sweep: sweep files checked at their lines, runs on a 2-worker LocalCluster equal to a
serial run, packed runs equal to runs alone, resume, a failing run, a killed worker, Ctrl-C."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from cpgflow import sweep
from cpgflow.runtime.cli import main
from cpgflow.sweep import engine
from cpgflow.sweep.table import ROWS, read_table

HERE = Path(__file__).parent
VOLATILE = ("wall_s", "worker")


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(c)
    yield c, client
    client.close()
    c.close()


def _stable(rows):
    return [{k: v for k, v in r.items() if k not in VOLATILE} for r in rows]


def _loop(**extra):
    return {
        "name": "loop",
        "run": "graph",
        "params": {"graph": str(HERE / "loop.yaml"), "ticks": 200},
        "axes": {"gain.k": [0.0, 0.25, 0.5, 0.75], "drive.value": [0.5, 1.0]},
        "metrics": ["delay.y:last", "delay.y:mean", "delay.y:max"],
        **extra,
    }


# ----- the file ---------------------------------------------------------------------------------
BAD = {
    "unknown_kind": ("run: grahp\n", 1, 6, "unknown kind of run 'grahp' — did you mean 'graph'?"),
    "unknown_name": (
        "run: untrapping\naxes:\n  conditon: [chaos]\n",
        3,
        3,
        "'conditon' is neither a parameter of kind 'untrapping' nor a --set path (block.param) — did you "
        "mean 'condition'?",
    ),
    "bad_value": (
        "run: untrapping\naxes:\n  seed: [1, -3]\n",
        3,
        13,
        "seed: Input should be greater than or equal to 0 (got -3)",
    ),
    "unknown_metric": (
        "run: untrapping\nmetrics: [escaped, escpaed_s]\n",
        2,
        20,
        "unknown metric 'escpaed_s' of kind 'untrapping' — did you mean 'escaped'?",
    ),
    "unknown_field": ("run: untrapping\naxis:\n  seed: [1]\n", 2, 1, "unknown field 'axis' in sweep"),
    "bad_range": (
        "run: untrapping\naxes:\n  seed: {range: [5, 1]}\n",
        3,
        17,
        "'to' (1) is less than 'from' (5)",
    ),
    "report_rate": (
        "run: untrapping\nmetrics: [escaped]\nreport: {rate: escape}\n",
        3,
        16,
        "report.rate: 'escape' is not a metric the rows keep — did you mean 'escaped'?",
    ),
    "set_path": (
        "run: untrapping\nsets: {controller.pre.nope.threshold: 1}\n",
        2,
        8,
        "controller.pre.nope.threshold: no block named 'nope' in subgraph 'controller.pre'",
    ),
    "empty": ("# nothing\n", 1, 1, "the sweep file is empty"),
    "no_graph": (
        "run: graph\nparams: {graph: nope.yaml, ticks: 3}\nmetrics: [a.y]\n",
        2,
        10,
        "graph: no graph file",
    ),
    "bad_condition": (
        "run: untrapping\naxes: {condition: [chaos, '13']}\n",
        2,
        8,
        "condition: '13' is neither chaos, a period K (1-12) nor lcK",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_sweep_file_is_one_located_line_and_exit_2(case, tmp_path, capsys):
    text, line, col, message = BAD[case]
    f = tmp_path / f"{case}.yaml"
    f.write_text(text)
    assert main(["sweep", str(f), "--out", str(tmp_path / "out"), "--dry-run"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(f"{f}:{line}:{col}: "), err[0]
    assert message in err[0]
    assert not (tmp_path / "out").exists()


def test_the_json_schema_of_sweep_files(capsys):
    import jsonschema
    import yaml

    assert main(["schema", "--sweep"]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    for f in (HERE.parents[1] / "examples" / "sweeps").glob("*.yaml"):
        jsonschema.validate(yaml.safe_load(f.read_text()), schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"run": "graph", "axes": {"x": {"range": [1]}}}, schema)


def test_axes_listed_runs_and_draws_expand_in_order():
    p = sweep.as_plan(
        {
            "run": "untrapping",
            "runs": [{"condition": "chaos"}, {"condition": "5"}],
            "axes": {"seed": {"range": [1, 5, 2]}},
            "samples": {"n": 2, "seed": 7, "draws": {"seconds": {"uniform": [10, 20]}}},
        }
    )
    points = [r.point for r in p.runs]
    assert [(q["condition"], q["seed"]) for q in points] == [
        (c, s) for c in ("chaos", "5") for s in (1, 3, 5) for _ in range(2)
    ]
    draws = [q["seconds"] for q in points[:2]]
    assert all(10 <= d < 20 for d in draws) and draws[0] != draws[1]
    assert [q["seconds"] for q in points[2:4]] == draws  # the same draws at every point
    again = sweep.as_plan(p.sweep)
    assert [r.key for r in again.runs] == [r.key for r in p.runs]  # keys: the spec's hash
    assert len({r.key for r in p.runs}) == len(p.runs)
    assert p.columns == ["condition", "seed", "seconds"]


# ----- running ----------------------------------------------------------------------------------
def test_a_cluster_gives_the_rows_of_a_serial_run(cluster, tmp_path):
    _, client = cluster
    serial = sweep.run(_loop(), out=tmp_path / "serial", serial=True, progress=False)
    dask = sweep.run(_loop(), client=client, out=tmp_path / "dask", progress=False)
    assert len(serial.rows) == 8 and all(r["status"] == "ok" for r in serial.rows)
    assert _stable(dask.rows) == _stable(serial.rows)
    assert {r["worker"] for r in dask.rows} <= set(client.scheduler_info()["workers"])
    # x(t+1) = k x(t) + d from 0: the last value of 200 ticks is d (1 - k^199) / (1 - k)
    for r in serial.rows:
        k, d = r["gain.k"], r["drive.value"]
        assert r["delay.y:last"] == pytest.approx(d * (1 - k**199) / (1 - k))
    table = read_table(tmp_path / "dask")
    assert _stable(table) == _stable(dask.rows)  # the CSV reads back as the rows


def test_packed_runs_equal_runs_alone(tmp_path):
    spec = {
        "run": "graph",
        "params": {"graph": str(HERE / "cpg.yaml"), "ticks": 1500},
        "axes": {"cpg.lam": [0.05, 0.01, 0.002], "inputs.p": [4, 5, 6, 9]},
        "metrics": ["cpg.mu:last", "cpg.x1:last", "cpg.x1:std"],
    }
    plan = sweep.as_plan(spec)
    assert [len(t) for t in engine.tasks(plan, plan.runs)] == [12]  # one batched simulator
    packed = sweep.run(spec, out=tmp_path / "packed", serial=True, progress=False)
    alone = sweep.run({**spec, "pack": 1}, out=tmp_path / "alone", serial=True, progress=False)
    assert _stable(packed.rows) == _stable(alone.rows)
    mu = {(r["cpg.lam"], r["inputs.p"]): r["cpg.mu:last"] for r in alone.rows}
    assert mu[(0.05, 4)] == pytest.approx(-0.955503, abs=1e-5)  # README: μ* of p = 4 at λ = 0.05


def test_resume_runs_only_what_is_missing(tmp_path, capsys):
    out = tmp_path / "out"
    first = sweep.run(_loop(), out=out, serial=True, progress=False)
    assert (first.ran, first.skipped) == (8, 0)
    log = out / ROWS
    lines = log.read_text().splitlines(keepends=True)
    # three rows lost, the last cut off half-way as a crash would leave it
    log.write_text("".join(lines[:5]) + lines[5][: len(lines[5]) // 2])
    again = sweep.run(_loop(), out=out, resume=True, serial=True, progress=False)
    assert (again.ran, again.skipped) == (3, 5)
    assert _stable(again.rows) == _stable(first.rows)
    third = sweep.run(_loop(), out=out, serial=True, progress=False)  # a rerun into the same --out
    assert (third.ran, third.skipped) == (0, 8)
    with pytest.raises(sweep.SweepError, match="holds the results of another sweep"):
        sweep.run(_loop(axes={"gain.k": [0.1]}), out=out, serial=True, progress=False)
    with pytest.raises(sweep.SweepError, match="holds no sweep to resume"):
        sweep.run(_loop(), out=tmp_path / "new", resume=True, serial=True, progress=False)


def test_a_failing_run_is_recorded_and_the_rest_finish(cluster, tmp_path, capsys):
    _, client = cluster
    spec = _loop(axes={"gain.k": [0.5, 1e300, 0.25]})  # k = 1e300 overflows within 3 ticks
    res = sweep.run(spec, client=client, out=tmp_path / "out", progress=False)
    status = [r["status"] for r in res.rows]
    assert status == ["ok", "failed", "ok"]
    bad = res.rows[1]
    assert bad["error"].startswith("NonFiniteError: ")
    assert "non-finite value: block 'gain' (Gain) output 'y' is inf at tick 2" in bad["error"]
    assert "Traceback" in bad["traceback"] and bad["delay.y:last"] is None
    again = sweep.run(spec, client=client, out=tmp_path / "out", progress=False)
    assert again.ran == 0  # a failed run is done: kept as failed
    retried = sweep.run(spec, client=client, out=tmp_path / "out", retry_failed=True, progress=False)
    assert retried.ran == 1 and retried.rows[1]["status"] == "failed"
    f = tmp_path / "s.yaml"
    import yaml

    f.write_text(yaml.safe_dump(spec))
    code = main(["sweep", str(f), "--out", str(tmp_path / "cli"), "--serial", "--quiet"])
    out, err = capsys.readouterr()
    assert code == 1
    assert "3/3 runs done (3 ran now, 0 were done before), 1 failed" in out
    assert "first failure" in err and "non-finite value" in err


def _slow(n: int, ticks: int = 150_000) -> dict:
    return {
        "name": "slow",
        "run": "graph",
        "params": {"graph": str(HERE / "slow.yaml"), "ticks": ticks},
        "axes": {"drive.value": [round(0.01 * i, 2) for i in range(1, n + 1)]},
        "metrics": ["n5.y:last"],
    }


def test_a_killed_worker_loses_no_run(cluster, tmp_path):
    _, client = cluster
    out = tmp_path / "out"
    killed = []

    def kill_one() -> None:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if (out / ROWS).exists() and (out / ROWS).read_text().count("\n") >= 1:
                pids = client.run(os.getpid)
                busy = [a for a, tasks in client.processing().items() if tasks]
                if busy:
                    os.kill(pids[busy[0]], signal.SIGKILL)
                    killed.append(busy[0])
                    return
            time.sleep(0.05)

    t = threading.Thread(target=kill_one)
    t.start()
    res = sweep.run(_slow(8), client=client, out=out, progress=False)
    t.join()
    assert killed, "no worker was busy to kill"
    assert len(res.rows) == 8 and all(r["status"] == "ok" for r in res.rows)
    serial = sweep.run(_slow(8), out=tmp_path / "serial", serial=True, progress=False)
    assert [r["n5.y:last"] for r in res.rows] == [r["n5.y:last"] for r in serial.rows]
    client.wait_for_workers(2, timeout=60)  # the nanny has restarted it


def test_ctrl_c_keeps_a_table_that_resume_completes_on_a_scheduler_address(cluster, tmp_path):
    import yaml

    c, _ = cluster
    f = tmp_path / "slow.yaml"
    f.write_text(yaml.safe_dump(_slow(12, ticks=400_000)))  # about 1.5 s a run: Ctrl-C comes mid-sweep
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "cpgflow.runtime.cli", "sweep", str(f), "--out", str(out)]
    cmd += ["--scheduler", c.scheduler_address, "--quiet"]
    proc = subprocess.Popen(  # Ctrl-C as at a terminal (an xdist worker runs with SIGINT ignored)
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (
        (out / ROWS).exists() and (out / ROWS).read_text().count("\n") >= 1
    ):
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "--resume" in err
    kept = read_table(out)
    assert 1 <= len(kept) < 12 and all(r["status"] == "ok" for r in kept)
    done = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (
        f"12/12 runs done ({12 - len(kept)} ran now, {len(kept)} were done before), none failed"
        in done.stdout
    )
    assert len(read_table(out)) == 12


def test_the_report_draws_rates_with_wilson_intervals(tmp_path):
    from cpgflow.sweep.report import rates, report, wilson

    lo, hi = wilson(10, 20)
    assert (round(lo, 4), round(hi, 4)) == (0.2993, 0.7007)  # Wilson's interval for 10/20
    assert wilson(0, 20)[0] == 0.0 and wilson(20, 20)[1] == 1.0
    rows = [{"status": "ok", "c": c, "e": e} for c, e in [("a", True), ("a", False), ("b", True)]]
    rows.append({"status": "failed", "c": "b", "e": None})
    stats = rates(rows, "e", ["c"])
    assert [(s["group"], s["k"], s["n"], s["failed"]) for s in stats] == [
        ({"c": "a"}, 1, 2, 0),
        ({"c": "b"}, 1, 1, 1),
    ]
    png, md = report(rows, "e", ["c"], tmp_path, "t")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| c = a | 1 | 2 | 0.500 |" in md.read_text()


def test_recordings_are_kept_only_when_asked(tmp_path):
    from cpgflow.runtime import Recording

    res = sweep.run(_loop(recordings=True), out=tmp_path / "rec", serial=True, progress=False)
    for row in res.rows:
        rec = Recording.load(tmp_path / "rec" / "runs" / row["run"] / "recording.npz")
        assert rec.ticks == 200 and rec["delay.y"][-1, 0] == row["delay.y:last"]
    sweep.run(_loop(), out=tmp_path / "none", serial=True, progress=False)
    assert not (tmp_path / "none" / "runs").exists()


@pytest.mark.slow
def test_a_sweep_of_the_main_job_keeps_its_summary_metrics_and_run_folders(tmp_path):
    spec = {
        "run": "main",
        "params": {"world": "flat", "seconds": 2.0},
        "axes": {"seed": [0, 1], "controller.gait.selector.force": [4, 5]},
        "metrics": ["forward_x_m", "mean_current_A", "time_in_period_s", "falls"],
        "recordings": True,
    }
    res = sweep.run(spec, out=tmp_path / "out", serial=True, progress=False)
    assert [r["status"] for r in res.rows] == ["ok"] * 4
    for r in res.rows:
        assert r["falls"] == 0 and r["mean_current_A"] > 0
        p = r["controller.gait.selector.force"]
        assert list(r["time_in_period_s"]) == [f"{p} ({'tripod' if p == 4 else 'tetrapod'})"]
        summary = json.loads((tmp_path / "out" / "runs" / r["run"] / "summary.json").read_text())
        assert summary["forward_x_m"] == r["forward_x_m"]
    assert res.rows[0]["mean_current_A"] != res.rows[2]["mean_current_A"]  # the seed: the sensor noise


def test_a_parquet_table_holds_the_same_rows(tmp_path):
    csv = sweep.run(_loop(), out=tmp_path / "csv", serial=True, progress=False)
    pq = sweep.run(_loop(), out=tmp_path / "pq", serial=True, progress=False, fmt="parquet")
    assert pq.table.name == "results.parquet" and not (tmp_path / "pq" / "results.csv").exists()
    assert _stable(read_table(pq.table)) == _stable(read_table(csv.table)) == _stable(csv.rows)


def test_the_report_pairs_runs_by_seed_with_mcnemar(tmp_path):
    from cpgflow.sweep.report import mcnemar_p, paired, report

    # chaos escapes on seeds 1-8, the periodic gait on 7-9 only: 6 pairs for chaos, 1 against
    rows = [{"status": "ok", "c": "chaos", "s": s, "e": s <= 8} for s in range(1, 11)]
    rows += [{"status": "ok", "c": "5", "s": s, "e": s in (7, 8, 9)} for s in range(1, 11)]
    assert paired(rows, "e", "c", "s", "chaos") == {"5": (6, 1, mcnemar_p(6, 1))}
    assert mcnemar_p(6, 1) == pytest.approx(8 / 128)  # P(6 or 7 of 7 discordant pairs)
    _, md = report(rows, "e", ["c"], tmp_path, "t", pair="s", baseline="chaos")
    text = md.read_text()
    assert "| c = 5 | 3 | 10 | 0.300 | [0.108, 0.603] | 0 | 6 / 1 | 0.0625 |" in text
    assert "| c = chaos | 8 | 10 | 0.800 |" in text and "McNemar" in text
    # two worlds with the same seeds: a run pairs with the one of its own world and seed only
    two = [dict(r, w=w, e=r["e"] if w == "a" or r["c"] == "5" else True) for w in ("a", "b") for r in rows]
    assert paired(two, "e", "c", ["w", "s"], "chaos") == {"5": (6 + 7, 1, mcnemar_p(13, 1))}
    # the seed alone would pair a run of one world with one of the other
    assert paired(two, "e", "c", "s", "chaos") != paired(two, "e", "c", ["w", "s"], "chaos")


def test_the_text_chart_draws_the_rate_and_its_interval_to_scale():
    from cpgflow.sweep.report import text_chart

    stats = [{"group": {"c": "a"}, "k": 1, "n": 2, "rate": 0.5, "low": 0.1, "high": 0.9}]
    lines = text_chart(stats, "e", width=10).splitlines()
    assert lines[2] == "a  █████      0.500  1/2"
    assert lines[3] == "    ├───────┤ [0.100, 0.900]"  # 0.1 and 0.9 of 10 columns
