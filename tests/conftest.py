import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def case():
    from hoistcable.symbolic.config import paper_case

    return paper_case()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def running_scheduler():
    """A dask scheduler and two single-threaded workers started as a user would (``dask
    scheduler``, ``dask worker ADDRESS --nthreads 1``): its address and the workers'."""
    dask = shutil.which("dask", path=os.path.dirname(sys.executable))
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env}
    processes = [
        subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
            **quiet,
        )
    ]
    worker = [dask, "worker", address, "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1"]
    try:
        for _ in range(2):
            processes.append(subprocess.Popen(worker, **quiet))
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
            workers = set(client.scheduler_info()["workers"])
        yield address, workers
    finally:
        for process in reversed(processes):
            process.send_signal(signal.SIGINT)
        deadline = time.monotonic() + 30
        for process in reversed(processes):
            try:
                process.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
