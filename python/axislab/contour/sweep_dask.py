"""The chunks of a sweep on a Dask cluster (``axislab sweep --dask``; docs/sweep.md "On a cluster").

Each chunk is one task that runs the core's batch entry (:func:`axislab.contour.batch.run_batch`) for
every controller and path on its points, on a worker; the sweep scenario (its parsed objects, a few kB)
is sent to every worker once, not with each task. The figures are those of the local backend bit for
bit: the same batch on the same points (a batch's figures do not depend on its threads).

From Python::

    from axislab.contour.sweep import sweep_report
    from axislab.contour.sweep_dask import DaskChunks

    with DaskChunks.connect("local", workers=2) as ex:
        report = sweep_report("examples/sweep-corner.toml", executor=ex)
"""

from __future__ import annotations

import contextlib
import os
import re
import signal

from axislab.exceptions import InputError

#: Seconds to wait for a scheduler to answer and for its first worker.
CONNECT_TIMEOUT = 20.0

_ADDRESS = re.compile(r"^tcp://[^\s/:]+:\d{1,5}$")


def need_distributed(option="--dask"):
    """Raise :class:`InputError` naming ``option`` and the install command when dask.distributed is
    not installed."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise InputError(option, "dask", 'dask.distributed installed (pip install "axislab[dask]", or '
                         'pip install "dask[distributed]")') from None


def cores():
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:                       # not Linux
        return os.cpu_count() or 1


@contextlib.contextmanager
def _sigint_ignored():
    try:
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:                            # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


def _version():
    from axislab import __version__

    return __version__


def _run(job, cols):
    return job(cols)


class DaskChunks:
    """Run a sweep's chunks as tasks of a ``distributed.Client``.

    Parameters
    ----------
    client : distributed.Client
        Connected to a scheduler with workers that have this axislab installed.
    window : int, optional
        Chunks in flight at once (default: four per worker thread), so that a sweep of 10^4 chunks
        does not put them all on the scheduler at once.
    owned : tuple
        Objects closed with this one (the client and the cluster :meth:`connect` made).
    """

    def __init__(self, client, window=None, owned=()):
        self.client, self.window, self.owned = client, window, owned

    @classmethod
    def connect(cls, address, workers=None, window=None):
        """Connect to a cluster for a sweep (what ``axislab sweep --dask`` does).

        Parameters
        ----------
        address : str
            ``"local"``: a LocalCluster of ``workers`` processes on this machine, the cores shared out
            among them as threads; or a running scheduler's ``tcp://HOST:PORT``.
        workers : int, optional
            With ``"local"``: worker processes (default one per core).
        window : int, optional
            As :class:`DaskChunks`.

        Returns
        -------
        DaskChunks
            Owning the client (and the LocalCluster): close it, or use it in a ``with`` block.

        Raises
        ------
        InputError
            Naming ``--dask`` (or ``--workers``): dask.distributed not installed, a malformed address,
            no scheduler or no worker answering within :data:`CONNECT_TIMEOUT`, or workers whose
            axislab is not this version (their figures could differ).
        """
        need_distributed()
        import logging

        from distributed import Client, LocalCluster

        if address == "local":
            n = workers or cores()
            # The worker processes inherit SIGINT ignored: a terminal's Ctrl-C (sent to the whole process
            # group) is this process's to handle, which cancels the tasks and closes the cluster.
            with _sigint_ignored():
                cluster = LocalCluster(n_workers=n, threads_per_worker=max(1, cores() // n), processes=True,
                                       dashboard_address=":0", silence_logs=logging.ERROR)
            client = Client(cluster)
            ex = cls(client, window, (client, cluster))
        else:
            if not isinstance(address, str) or not _ADDRESS.match(address):
                raise InputError("--dask", address, "local, or a running scheduler's address tcp://HOST:PORT")
            if workers is not None:
                raise InputError("--workers", workers, "--dask local (a running scheduler has its own workers)")
            try:
                client = Client(address, timeout=CONNECT_TIMEOUT)
            except (OSError, TimeoutError) as e:
                raise InputError("--dask", address, f"a running scheduler at this address (none answered in "
                                 f"{CONNECT_TIMEOUT:g} s: {type(e).__name__})") from None
            ex = cls(client, window, (client,))
        try:
            ex.client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
            versions = ex.client.run(_version)
        except Exception as e:                    # no worker, or one that cannot import axislab
            ex.close()
            raise InputError("--dask", address, f"a scheduler with workers that have axislab {_version()} "
                             f"installed ({type(e).__name__}: {(str(e).splitlines() or [''])[0]})") from None
        bad = {w: v for w, v in versions.items() if v != _version()}
        if bad:
            ex.close()
            w, v = next(iter(bad.items()))
            raise InputError("--dask", address, f"workers with axislab {_version()}, as here (worker {w} has {v})")
        return ex

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Close the client and the cluster this object made."""
        for o in self.owned:
            try:
                o.close()
            except Exception:                     # closing after Ctrl-C: nothing left to keep
                pass
        self.owned = ()

    def threads(self):
        """Worker threads of the cluster (each runs one chunk at a time)."""
        return sum(self.client.nthreads().values()) or 1

    def run(self, job, chunks, step):
        """Yield ``(idx, [figures per pair])`` for each ``(idx, cols)`` of ``chunks`` as the tasks
        finish (in any order), calling ``step(runs)`` before each; on the way out (the last chunk,
        Ctrl-C, an error) the tasks still pending are cancelled."""
        from distributed import as_completed

        client = self.client
        if job.threads is None:                   # the cluster's threads run the chunks: one core each
            job = type(job)(job.sw, 1, job.master)
        shipped = client.scatter(job, broadcast=True, hash=False)
        pending, done = {}, as_completed()
        todo = iter(chunks)

        def top_up():
            # The window follows the cluster's size (an adaptive or jobqueue cluster grows as it goes).
            window = self.window or 4 * self.threads()
            for idx, cols in todo:
                f = client.submit(_run, shipped, cols, pure=False)
                pending[f] = idx
                done.add(f)
                if len(pending) >= window:
                    return

        try:
            top_up()
            for f in done:
                out = f.result()
                idx = pending.pop(f)
                f.release()
                step(len(idx) * len(out))
                yield idx, out
                top_up()
        finally:
            if pending:
                client.cancel(list(pending))
            shipped.release()
