"""cdpr.sweep: the same frame from a plain loop, a LocalCluster of 2 workers and a scheduler with two workers
started as separate processes (as on two machines), all on 127.0.0.1; a failing sample keeps its error; an
unknown override is refused before anything runs; the self-calibration study's draws are the tool's own runs, and
a draw the tool refuses keeps its reason and fails the study."""
import json
import os
import re
import subprocess
import sys
import time

import pytest

import cdpr
import cdpr.sweep
from conftest import SHORT_RUN

distributed = pytest.importorskip("distributed")

SAMPLES = [{**SHORT_RUN, "seed": s, "mass_kg": m} for s, m in ((1, 400), (2, 500), (3, 550), (4, 600))]


@pytest.fixture(scope="module")
def serial_frame():
    return cdpr.sweep.run(SAMPLES, scenario="cogiro-trajectory", client="serial")


def test_rows_hold_the_parameters_and_the_summary_in_order(serial_frame):
    frame = serial_frame
    assert list(frame["seed"]) == [1, 2, 3, 4] and list(frame["mass_kg"]) == [400, 500, 550, 600]
    assert list(frame["result.mass_kg"]) == [400, 500, 550, 600]  # the summary's own field, kept beside it
    assert list(frame["error"]) == ["", "", "", ""]
    one = cdpr.sim.run("cogiro-trajectory", **SAMPLES[2])
    assert frame.loc[2, "tracking_error_max_mm"] == one["tracking_error_max_mm"]
    assert frame.loc[2, "dX_end_mm"] == one["dX_end_mm"]


def test_local_cluster_of_two_workers_gives_the_serial_frame(serial_frame):
    loopback = cdpr.sweep.LOOPBACK_HTTP
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=loopback, worker_dashboard_address=loopback) as cluster, \
            distributed.Client(cluster) as client:
        frame = cdpr.sweep.run(SAMPLES, scenario="cogiro-trajectory", client=client)
        assert len(client.scheduler_info()["workers"]) == 2
    assert cdpr.sweep.comparable(frame).equals(cdpr.sweep.comparable(serial_frame))


def _start(args, log):
    # Its own session: stopped below by its own process group, with whatever it started.
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})


def _stop(procs):
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, 15)
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, 9)
            p.wait()


def test_scheduler_and_two_worker_processes_on_loopback_give_the_serial_frame(serial_frame, tmp_path):
    scheduler_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "cluster.log", "w")
    procs = []
    try:
        # --port 0: the scheduler picks a free port on 127.0.0.1 and writes its address to the file.
        # --no-dashboard still serves HTTP (health, metrics), on every interface unless given an address.
        procs.append(_start(["dask-scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                             "--dashboard-address", "127.0.0.1:0", "--scheduler-file", str(scheduler_file)], log))
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            assert procs[0].poll() is None, (tmp_path / "cluster.log").read_text()
            time.sleep(0.2)
        assert scheduler_file.exists(), (tmp_path / "cluster.log").read_text()
        for _ in range(2):
            procs.append(_start(["dask-worker", "--scheduler-file", str(scheduler_file), "--host", "127.0.0.1",
                                 "--nthreads", "1", "--no-nanny", "--no-dashboard", "--dashboard-address",
                                 "127.0.0.1:0"], log))
        with distributed.Client(scheduler_file=str(scheduler_file), timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            workers = client.scheduler_info()["workers"]
            assert len(workers) == 2 and all(re.match(r"tcp://127\.0\.0\.1:", w) for w in workers)
            assert client.scheduler.address.startswith("tcp://127.0.0.1:")
            frame = cdpr.sweep.run(SAMPLES, scenario="cogiro-trajectory", client=client.scheduler.address)
    finally:
        _stop(procs)
        log.close()
    assert all(p.poll() is not None for p in procs)
    assert cdpr.sweep.comparable(frame).equals(cdpr.sweep.comparable(serial_frame))


def test_failing_sample_comes_back_with_its_error_text():
    # max_duration_s 1 loads (a valid key and value) but the run refuses the 2.5 s trajectory before it starts.
    samples = [SAMPLES[0], {**SHORT_RUN, "max_duration_s": 1}, SAMPLES[1]]
    frame = cdpr.sweep.run(samples, scenario="cogiro-trajectory", client="serial")
    assert len(frame) == 3
    assert frame.loc[0, "error"] == "" and frame.loc[2, "error"] == ""
    assert "max_duration_s" in frame.loc[1, "error"] and "SimError" in frame.loc[1, "error"]
    assert frame.loc[1, "max_duration_s"] == 1


def test_unknown_override_is_refused_before_any_sample_runs(monkeypatch):
    calls = []
    monkeypatch.setattr(cdpr.sim._core, "run", lambda *a: calls.append(a) or pytest.fail("a run started"))
    with pytest.raises(cdpr.CdprError, match=r"sample 1 .*unknown override 'mass_kgg'"):
        cdpr.sweep.run([SAMPLES[0], {"mass_kgg": 3}], scenario="cogiro-trajectory", client="serial")
    assert calls == []


def _listening_addresses():
    """(address, port) of every TCP socket in LISTEN in this network namespace (/proc/net/tcp and tcp6)."""
    found = []
    for name, width in (("/proc/net/tcp", 8), ("/proc/net/tcp6", 32)):
        try:
            lines = open(name).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            local, state = fields[1], fields[3]
            if state != "0A":  # TCP_LISTEN
                continue
            address, port = local.split(":")
            assert len(address) == width
            found.append((address, int(port, 16)))
    return found


def test_the_local_cluster_listens_on_loopback_only():
    # The network-safety rule: the scheduler, the workers and every HTTP server of theirs (health, metrics,
    # dashboard) bind 127.0.0.1, never 0.0.0.0 or another interface. Checked on the kernel's socket table, not
    # on what dask reports, for every port the cluster says it uses.
    with cdpr.sweep._local_cluster(2) as cluster, distributed.Client(cluster) as client:
        info = client.scheduler_info()
        ports = {int(info["address"].rsplit(":", 1)[1])} | {int(p) for p in info.get("services", {}).values()}
        for address, worker in info["workers"].items():
            ports.add(int(address.rsplit(":", 1)[1]))
            ports |= {int(p) for p in worker.get("services", {}).values()}
        assert len(ports) >= 4, ports  # the scheduler, its HTTP server, and at least the two workers
        listening = [(a, p) for a, p in _listening_addresses() if p in ports]
    loopback4 = "0100007F"  # 127.0.0.1 as /proc/net/tcp writes it
    assert listening, ports
    assert all(a == loopback4 for a, _ in listening), listening
    assert {p for _, p in listening} == ports, (ports, listening)


def _sweep_calibration(tmp_path, *args):
    return subprocess.run([sys.executable, "-m", "cdpr.sweep", "calibration", "--out", str(tmp_path), *args],
                          capture_output=True, text=True, timeout=240,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}, check=False)


def test_calibration_draws_on_two_workers_are_the_tools_own(tmp_path):
    # Each draw on the cluster is one run of the tool: its fields are those of the tool run by hand.
    tool = os.environ["CDPR_SELF_CALIBRATION"]
    run = _sweep_calibration(tmp_path, "--draws", "3", "--first-seed", "4", "--workers", "2", "--tool", tool,
                             "--", "--held-out", "5")
    assert run.returncode == 0, run.stdout + run.stderr
    import pandas  # noqa: PLC0415 - the sweep's own dependency
    frame = pandas.read_csv(tmp_path / "draws.csv", keep_default_na=False, float_precision="round_trip")
    assert list(frame["seed"]) == [4, 5, 6]
    for k, seed in enumerate((4, 5, 6)):
        by_hand = subprocess.run([tool, "--seed", str(seed), "--json", "--held-out", "5"], capture_output=True,
                                 text=True, check=True)
        want = json.loads(by_hand.stdout)["calibration"]
        assert frame.loc[k, "status"] == want["status"] == "ok"
        assert frame.loc[k, "error"] == ""
        for field in ("exit_point_error_max_mm", "encoder_zero_error_max_mm", "axial_stiffness_error_max",
                      "verification_dX_max_mm_after"):
            assert float(frame.loc[k, field]) == want[field], (seed, field)  # CSV keeps a double's 17 digits
    assert "3 draws, 3 solved" in (tmp_path / "summary.md").read_text()


def test_a_calibration_draw_the_tool_refuses_keeps_its_reason_and_fails_the_sweep(tmp_path):
    run = _sweep_calibration(tmp_path, "--draws", "2", "--serial", "--tool", os.environ["CDPR_SELF_CALIBRATION"],
                             "--", "--hold-samples", "0")
    assert run.returncode == 1, run.stdout + run.stderr
    assert run.stdout.count("--hold-samples '0' must be a number in [1, 1e+06]") == 2, run.stdout
    assert "2 with an error" in run.stdout
