"""The Dask cluster a study runs on: a local cluster of worker processes by
default, or the running scheduler at an address (a company cluster, or HPC
through dask-jobqueue). The workers get this package and the validation
runner it uses as an uploaded archive, so they need only fmpy, numpy and
distributed installed, not a copy of the repository. A long-lived worker
keeps the code it imported first."""

import contextlib
import tempfile
import zipfile
from pathlib import Path

from dask.distributed import Client, LocalCluster

ROOT = Path(__file__).resolve().parent.parent
#: The packages the workers import.
PACKAGES = ("study", "validation")


def _code_archive(directory):
    archive = Path(directory) / "activearm_study_code.zip"
    with zipfile.ZipFile(archive, "w") as z:
        for package in PACKAGES:
            for path in sorted((ROOT / package).glob("*.py")):
                z.write(path, f"{package}/{path.name}")
    return archive


@contextlib.contextmanager
def connect(scheduler=None, workers=2):
    """A client on the scheduler at `scheduler` (tcp://host:port), or on a
    local cluster of `workers` single-threaded processes."""
    cluster = None
    if scheduler:
        client = Client(scheduler, timeout="30s")
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0")
        client = Client(cluster)
    try:
        with tempfile.TemporaryDirectory() as directory:
            client.upload_file(str(_code_archive(directory)))
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
