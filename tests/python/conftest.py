"""Shared fixtures of the Python tests (run by scripts/test.sh against the release build)."""

import os
import pathlib
import shutil
import tempfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def rlnav_cli() -> pathlib.Path:
    """The `rlnav` command line of the same build ($RLNAV_CLI, else build/release/tools/rlnav)."""
    path = pathlib.Path(os.environ.get("RLNAV_CLI", ROOT / "build" / "release" / "tools" / "rlnav"))
    if not path.is_file():
        pytest.fail(f"the rlnav command line is needed for the C++/Python equality tests: {path}")
    return path


class LocalCluster:
    """A Ray cluster on this machine (ray.cluster_utils.Cluster): a head node with no CPUs, so
    that work runs on the worker nodes, and worker nodes of one CPU each; every process listens on
    127.0.0.1 only, with no dashboard and no usage statistics."""

    def __init__(self, workers: int) -> None:
        from ray.cluster_utils import Cluster

        self.cluster = Cluster(
            initialize_head=True,
            connect=False,
            head_node_args={
                "num_cpus": 0,
                "include_dashboard": False,
                "object_store_memory": 150 * 2**20,
            },
        )
        self.workers = []
        for _ in range(workers):
            self.add_worker()

    @property
    def address(self) -> str:
        return self.cluster.address

    def add_worker(self):
        """A worker node of one CPU, in `workers`."""
        node = self.cluster.add_node(num_cpus=1, object_store_memory=100 * 2**20)
        self.cluster.wait_for_nodes()
        self.workers.append(node)
        return node

    def remove_worker(self, node) -> None:
        """Kills a worker node's processes (raylet, its workers and their children) at once, as
        if the machine died."""
        self.cluster.remove_node(node, allow_graceful=False)
        self.workers.remove(node)

    def shutdown(self) -> None:
        self.cluster.shutdown()


@pytest.fixture(scope="session")
def ray_cluster(rlnav_cli):
    """One local cluster (head + 2 worker nodes of 1 CPU) for every distributed test, with this
    process connected as the driver; shut down after the last test. The workers find the package
    and the `rlnav` program through the environment they inherit (PYTHONPATH, RLNAV_CLI)."""
    # Ray resolves 127.0.0.1 to the machine's outside address unless its "no multi-machine
    # cluster" switch is set, which keeps the GCS, raylets and workers on loopback.
    os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    os.environ.setdefault("RLNAV_CLI", str(rlnav_cli))
    # This run's scratch files (the driver's, and the workers', which inherit TMPDIR) go to a
    # directory of its own: the tests that check that no scratch directory is left behind then
    # see this run's only, also when another test run shares the machine's temp directory. Ray's
    # own session files stay where they were (RAY_TMPDIR).
    shared_tmp, tmpdir_before = tempfile.gettempdir(), os.environ.get("TMPDIR")
    scratch = tempfile.mkdtemp(prefix="rlnav-pytest-")
    os.environ.setdefault("RAY_TMPDIR", shared_tmp)
    os.environ["TMPDIR"] = scratch
    tempfile.tempdir = scratch
    import ray
    from ray._private import ray_constants

    if ray_constants.ENABLE_RAY_CLUSTER:
        pytest.fail("ray was imported before the ray_cluster fixture set its environment")
    cluster = LocalCluster(workers=2)
    try:
        ray.init(address=cluster.address, include_dashboard=False, log_to_driver=False)
        yield cluster
    finally:
        ray.shutdown()
        cluster.shutdown()
        tempfile.tempdir = None
        if tmpdir_before is None:
            os.environ.pop("TMPDIR")
        else:
            os.environ["TMPDIR"] = tmpdir_before
        shutil.rmtree(scratch, ignore_errors=True)
