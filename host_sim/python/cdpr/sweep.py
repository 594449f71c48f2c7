"""Many simulation runs (or workspace poses) on dask.distributed, one pandas row each, in the samples' order.

  import cdpr.sweep
  frame = cdpr.sweep.run([{"mass_kg": m, "seed": 1} for m in (400, 500, 600)], scenario="cogiro-trajectory")

run(samples, scenario=..., client=None): each sample is a dict of cdpr.sim.run overrides. The row holds the
sample's parameters, exit_code (cdpr_sim's), the summary's fields (nested ones as "a.b", lists as JSON text;
a field named like a parameter as "result.<name>") and "error": "" for a sample that ran and whose summary
names no error, else the error text (a sample that raised, a run that could not go on). No sample is dropped.

client: None runs on a distributed.LocalCluster of one single-threaded worker process per core, all on
127.0.0.1 (their HTTP servers too); a distributed.Client, or a scheduler address ("tcp://10.0.0.5:8786"), runs on
that cluster (dask-scheduler and dask-worker on each machine: docs/sweeps.md); "serial" runs a plain loop in
this process. Every sample is independent and seeded, so any client and worker count gives the same frame
(the timing columns, TIMING_COLUMNS, aside). A progress bar goes to stderr when it is a terminal.

Command line (CSV and PNG plots; docs/sweeps.md):
  python3 -m cdpr.sweep montecarlo --robot cogiro|camera --samples N [--first-seed S] [--out DIR]
  python3 -m cdpr.sweep grid --scenario S --param KEY=V1,V2,... [--param KEY=START:STOP:COUNT] [--out DIR]
  python3 -m cdpr.sweep workspace --robot cogiro|camera_robot [--grid NX,NY,NZ] [--orientations ...] [--out DIR]
  python3 -m cdpr.sweep benchmark [--samples N] [--scenario S]
each with [--scheduler ADDRESS | --workers N | --serial].
"""
import contextlib
import os
import sys
import time

import pandas as pd

from . import _sweep_tasks, sim

LOOPBACK_HTTP = "127.0.0.1:0"
# Columns that measure the machine, not the sample: they differ between two runs of the same frame.
TIMING_COLUMNS = ("wall_s", "realtime_factor", "time_split_s.plant", "time_split_s.coordinator_and_bus",
                  "time_split_s.winches", "measured_wall_s", "planned_wall_s")


def comparable(frame):
    """The frame without its TIMING_COLUMNS: what two runs of the same samples must give identically."""
    return frame.drop(columns=[c for c in frame.columns if c in TIMING_COLUMNS or c.endswith(".wall_s")])


def _local_cluster(n_workers):
    from distributed import LocalCluster  # noqa: PLC0415 - a serial run needs no distributed
    # Loopback only. The scheduler and each worker serve HTTP (health, metrics, the dashboard if bokeh is
    # there) whatever the dashboard setting, on every interface unless given an address: 127.0.0.1, a free
    # port. One single-threaded process per worker: the runs hold no GIL, but a crash then takes one sample.
    return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                        dashboard_address=LOOPBACK_HTTP, worker_dashboard_address=LOOPBACK_HTTP, silence_logs=40)


@contextlib.contextmanager
def connect(client=None, n_workers=None):
    """A distributed.Client for `client` (see run), or None for "serial"; closes what it opened."""
    if isinstance(client, str) and client == "serial":
        yield None
        return
    from distributed import Client  # noqa: PLC0415
    if client is None:
        with _local_cluster(n_workers or os.cpu_count() or 1) as cluster, Client(cluster) as c:
            yield c
    elif isinstance(client, str):
        with Client(client, timeout=30) as c:
            yield c
    elif isinstance(client, Client):
        yield client
    else:
        raise TypeError(f"client={client!r}: want None, 'serial', a scheduler address or a distributed.Client")


class _Progress:
    """A bar on stderr when it is a terminal: k/N done."""

    def __init__(self, total, label):
        self.total, self.label, self.done = total, label, 0
        self.on = total > 0 and sys.stderr.isatty()
        self.start = time.monotonic()

    def step(self):
        self.done += 1
        if self.on:
            width = 30
            filled = int(width * self.done / self.total)
            sys.stderr.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
                             f"{time.monotonic() - self.start:.0f} s")
            if self.done == self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def map_ordered(function, items, client=None, n_workers=None, label="sweep", error_row=None):
    """[function(*item) for item in items] on the client, in the items' order. A task that a worker could not
    finish (the worker died, the task raised past the row functions' own handling) becomes error_row(item,
    text) instead of being lost."""
    items = list(items)
    progress = _Progress(len(items), label)
    results = [None] * len(items)
    with connect(client, n_workers) as c:
        if c is None:
            for k, item in enumerate(items):
                results[k] = function(*item)
                progress.step()
            return results
        from distributed import as_completed  # noqa: PLC0415
        futures = c.map(function, *zip(*items), pure=False) if items else []
        index = {f.key: k for k, f in enumerate(futures)}
        for future in as_completed(futures):
            k = index[future.key]
            if future.status == "finished":
                results[k] = future.result()
            else:
                text = f"the task failed on the cluster: {_sweep_tasks.error_text(future.exception())}"
                results[k] = error_row(items[k], text) if error_row else {"error": text}
            progress.step()
    return results


def _parameter_error_row(item, text):
    _scenario, parameters = item
    return {**parameters, "exit_code": None, "error": text}


def run(samples, scenario="cogiro-trajectory", client=None, n_workers=None):
    """One row per sample (a dict of cdpr.sim.run overrides), in order: see the module's docstring. The
    overrides are checked before anything runs: a sample with an unknown key raises CdprError naming it."""
    samples = [dict(s) for s in samples]
    for k, s in enumerate(samples):
        sim.check_overrides(scenario, s, f"sample {k} {s}")
    rows = map_ordered(_sweep_tasks.simulation_row, [(scenario, s) for s in samples], client, n_workers,
                       error_row=_parameter_error_row)
    return _frame(rows)


def _frame(rows):
    frame = pd.DataFrame(rows)
    if "error" not in frame.columns:
        frame["error"] = ""
    frame["error"] = frame["error"].fillna("")
    return frame


def main(argv=None):
    """python3 -m cdpr.sweep: the studies' command line (cdpr/_sweep_cli.py)."""
    from . import _sweep_cli  # noqa: PLC0415 - the command line's studies and plots
    return _sweep_cli.main(argv)


if __name__ == "__main__":
    sys.exit(main())
