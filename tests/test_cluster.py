"""Sweeps on Dask: the same rows and front as in-process for any shard size and worker
count, a worker killed mid-run, and resuming an interrupted run."""

from __future__ import annotations

import os
import signal
import threading
import time

import polars as pl
import pyarrow.parquet as pq
import pytest

import rbla_sweep as rs
from rbla_sweep.sweep.cluster import local_cluster

from command import cli


@pytest.fixture(scope="module")
def client():
    c = local_cluster(2)
    yield c
    cluster = c.cluster
    c.close()
    cluster.close()


def parts(out):
    return pl.scan_parquet(str(out / "designs" / "*.parquet")).collect().sort("design_id")


@pytest.mark.parametrize("shard_size", [7_001, 20_000])
@pytest.mark.slow
def test_grid_on_dask_equals_in_process(client, tmp_path, shard_size):
    here = rs.grid(60_000, out=tmp_path / "here")
    there = rs.grid(60_000, out=tmp_path / "there", client=client, shard_size=shard_size)
    assert parts(tmp_path / "there").equals(pl.read_parquet(tmp_path / "here" / "designs"))
    # the parts' fields as the in-process run's: documented, required where never null
    one = pq.read_schema(next((tmp_path / "here" / "designs").glob("part-*.parquet"))).remove_metadata()
    assert all(pq.read_schema(p).remove_metadata().equals(one, check_metadata=True)
               for p in (tmp_path / "there" / "designs").glob("part-*.parquet"))
    assert there.pareto.equals(here.pareto)
    assert there.summary["feasible"] == here.summary["feasible"]
    assert there.summary["by_type"] == here.summary["by_type"]
    meta = rs.read_metadata(tmp_path / "there" / "pareto.parquet")
    # one folder holds one run: an in-process run there replaces the parts, and back
    small = rs.grid(2_000).designs
    assert small is not None
    rs.grid(2_000, out=tmp_path / "there")
    assert parts(tmp_path / "there").equals(small)
    rs.grid(2_000, out=tmp_path / "there", client=client, shard_size=1_000)
    assert parts(tmp_path / "there").equals(small)
    assert meta["shards"] == {"size": shard_size, "count": -(-here.summary["designs"] // shard_size)}


@pytest.mark.slow
def test_sample_on_dask_equals_in_process(client, tmp_path):
    here = rs.sample(30_000, method="sobol", seed=3, keep="feasible", out=tmp_path / "a")
    there = rs.sample(30_000, method="sobol", seed=3, keep="feasible", out=tmp_path / "b", client=client,
                      shard_size=4_096)
    assert parts(tmp_path / "b").equals(pl.read_parquet(tmp_path / "a" / "designs"))
    assert there.pareto.equals(here.pareto)


@pytest.mark.slow
def test_a_killed_worker_changes_nothing(client, tmp_path):
    want = rs.grid(80_000, fatigue=False)
    pids = list(client.run(os.getpid).values())
    seen = threading.Event()

    def killer():
        # once the first part exists the run is under way: kill a worker process
        while not list((tmp_path / "designs").glob("part-*.parquet")):
            time.sleep(0.01)
        os.kill(pids[0], signal.SIGKILL)
        seen.set()

    t = threading.Thread(target=killer, daemon=True)
    t.start()
    got = rs.grid(80_000, fatigue=False, out=tmp_path, client=client, shard_size=2_000)
    t.join(timeout=30)
    assert seen.is_set()
    rows = parts(tmp_path)
    assert rows["design_id"].to_list() == list(range(want.summary["designs"]))  # none missing, none twice
    assert rows.equals(want.designs)
    assert got.pareto.equals(want.pareto)
    assert not list((tmp_path / "designs").glob(".part-*"))  # no temporary part left behind
    client.wait_for_workers(2, timeout=30)


@pytest.mark.slow
def test_resume_after_an_interrupted_run(client, tmp_path):
    want = rs.grid(50_000, fatigue=False, space="thesis")

    def stop_after_two_shards(done, total):
        if done >= 2 * 5_000:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rs.grid(50_000, fatigue=False, space="thesis", out=tmp_path, client=client, shard_size=5_000, progress=stop_after_two_shards)
    assert not (tmp_path / "pareto.parquet").exists()  # the run did not finish
    # tasks already running when the run stopped may still finish their parts: let them, then
    # keep exactly two finished parts, whichever they are, so the state resumed from does not
    # depend on how many tasks the machine's load let through
    for _ in range(6000):  # a guard only: the loop ends as soon as the workers are idle
        if not any(client.processing().values()):
            break
        time.sleep(0.01)
    finished = sorted((tmp_path / "designs").glob("part-*.parquet"))
    assert len(finished) >= 2
    for extra in finished[2:]:
        extra.unlink()
    kept = {p.name: p.stat().st_mtime_ns for p in finished[:2]}
    got = rs.grid(50_000, fatigue=False, space="thesis", out=tmp_path, client=client, shard_size=5_000, resume=True)
    for name, mtime in kept.items():  # finished shards were read, not run again
        assert (tmp_path / "designs" / name).stat().st_mtime_ns == mtime
    assert parts(tmp_path).equals(want.designs)
    assert got.pareto.equals(want.pareto)
    # a part of another run (other settings) is not taken for this one's
    other = rs.grid(50_000, fatigue=False, space="thesis", out=tmp_path, client=client, shard_size=5_000, resume=True,
                    policy="ideal")
    assert not other.pareto.equals(got.pareto)




@pytest.mark.slow
def test_cli_workers_and_its_errors(tmp_path):
    r = cli("grid", "--n", "20000", "--workers", "2", "--shard-size", "5000", "--out", str(tmp_path / "o"), "--quiet")
    assert r.returncode == 0, r.stderr
    assert len(list((tmp_path / "o" / "designs").glob("part-*.parquet"))) >= 4
    for args, fragment in [(("--workers", "2", "--scheduler", "tcp://127.0.0.1:1"), "give one"),
                           (("--resume",), "for Dask runs"), (("--workers", "0"), "--workers"),
                           (("--scheduler", "tcp://127.0.0.1:9"), "cannot connect")]:
        bad = cli("grid", "--n", "1000", "--out", str(tmp_path / "x"), *args)
        assert bad.returncode == 2 and fragment in bad.stderr and "Traceback" not in bad.stderr, bad.stderr


@pytest.mark.slow
def test_a_local_cluster_opens_no_dashboard_port():
    import socket

    from rbla_sweep.sweep.cluster import local_cluster

    client = local_cluster(1)
    try:
        with socket.socket() as s:  # 8787 is free: nothing of ours listens there
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            s.bind(("127.0.0.1", 8787))
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()


@pytest.mark.slow
def test_a_design_of_a_dask_run_can_be_inspected(client, tmp_path):
    """Inspect reads a Dask run's parts."""
    out = tmp_path / "dask"
    rs.grid(6_000, out=out, client=client, shard_size=2_000)
    row = parts(out).filter(pl.col("feasible")).row(0, named=True)
    x = rs.inspect(out, design_id=row["design_id"])
    assert x.design["spring_type"] == row["spring_type"]


def test_a_shard_writes_the_rows_an_in_process_run_does(tmp_path):
    """A shard task run directly (no Dask: the fast tier's check of the shard's path): its
    parts, one per chunk, hold the in-process grid's rows of its range, and its last part
    records the shard for --resume."""
    import json

    from rbla_sweep.sweep.cluster import PART_KEY, Job, run_shard
    from rbla_sweep.space.dimensions import core_levels
    from rbla_sweep.sweep.run import Evaluator, plan

    p = rs.problem(vehicle="thesis-sedan", model="thesis")
    here = rs.grid(300, problem=p, keep="all", fatigue=False)
    objs = [("mpg_gain_pct", "max"), ("rbla_mass_kg", "min"), ("spring_length_m", "min")]
    job = Job(Evaluator("grid", core_levels(plan(300, problem=p))), p.context_args(), p.names, p.model, objs,
              "all", 64, {"run": "test"})
    (tmp_path / "designs").mkdir()
    tally = run_shard(job, 3, 100, 250, str(tmp_path))
    names = sorted(p.name for p in (tmp_path / "designs").iterdir())
    assert names == ["part-0000000000100.parquet", "part-0000000000164.parquet", "part-0000000000228.parquet"]
    rows = pl.read_parquet(tmp_path / "designs")
    assert rows.equals(here.designs.filter(pl.col("design_id").is_between(100, 249)))
    done = json.loads(pq.read_metadata(tmp_path / "designs" / names[-1]).metadata[PART_KEY.encode()])
    assert (done["index"], done["start"], done["end"], done["parts"]) == (3, 100, 250, names) and tally.designs == 150
    assert all(PART_KEY.encode() not in (pq.read_metadata(tmp_path / "designs" / n).metadata or {}) for n in names[:-1])
