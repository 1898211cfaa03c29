"""Connecting to a Ray cluster, the errors of rlnav.distributed, and what its modules share."""

from __future__ import annotations

import os
import socket
import threading
from typing import Any


class DistributedError(RuntimeError):
    """Base of the errors rlnav.distributed raises on the driver."""


class ClusterError(DistributedError):
    """No Ray cluster at the address, or it did not answer in time, or it lacks the resources."""


class WorkerError(DistributedError):
    """Work failed on a worker: its scenario or policy did not load, or an episode raised. The
    message names the node and carries the worker's own message; ``__cause__`` is Ray's error."""


class TrialError(DistributedError):
    """A sweep trial failed (``rlnav train`` exited with an error, or it raised on its worker)."""


def _host_port(address: str) -> tuple[str, int]:
    rest = address.split("://", 1)[1] if "://" in address else address
    host, sep, port = rest.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise ClusterError(
            f"address: expected host:port (or ray://host:port, 'auto', None), got {address!r}"
        )
    return host.strip("[]"), int(port)


def connect(address: str | None = None, timeout: float = 30.0, **init_kwargs: Any) -> None:
    """Connects this process to Ray once; later calls (and every rlnav.distributed function) reuse
    the connection. ``address`` is an existing cluster's ``host:port`` (the head's GCS port,
    ``ray start --head`` prints it), ``ray://host:port`` (Ray Client), ``"auto"`` (the cluster
    started on this machine), or None: a Ray session already open in this process, else a new
    local one (``ray.init()`` with this machine's cores). ``init_kwargs`` go to ``ray.init``.

    An address that refuses or does not accept a TCP connection within ``timeout`` seconds, or
    that accepts one but does not complete Ray's handshake within ``timeout`` seconds, is a
    :class:`ClusterError` naming it; nothing waits longer than ``timeout``.
    """
    import ray

    if ray.is_initialized():
        return
    init_kwargs.setdefault("include_dashboard", False)
    init_kwargs.setdefault("log_to_driver", True)
    if address in (None, "local"):
        ray.init(**init_kwargs)
        return
    if address != "auto":
        host, port = _host_port(address)
        try:
            with socket.create_connection((host, port), timeout=timeout):
                pass
        except OSError as e:
            raise ClusterError(
                f"no Ray cluster at {address!r}: {e.strerror or e} (start one with `ray start "
                f"--head --port {port}` on {host}, or give the address it printed)"
            ) from e
    outcome: dict[str, BaseException] = {}

    def init() -> None:
        try:
            ray.init(address=address, **init_kwargs)
        except BaseException as e:  # handed to the caller below
            outcome["error"] = e

    thread = threading.Thread(target=init, name="rlnav-ray-connect", daemon=True)
    thread.start()
    thread.join(timeout)
    if thread.is_alive():
        raise ClusterError(
            f"the Ray cluster at {address!r} accepted a connection but did not answer within "
            f"{timeout:g} s (is it a Ray head's GCS port, and the same Ray version "
            f"{ray.__version__}?)"
        )
    if "error" in outcome:
        e = outcome["error"]
        raise ClusterError(f"could not connect to the Ray cluster at {address!r}: {e}") from e


def driver_node_id() -> str:
    import ray

    return ray.get_runtime_context().get_node_id()


def cluster_cpus() -> int:
    import ray

    return int(ray.cluster_resources().get("CPU", 0))


def node_of_current_worker() -> str:
    import ray

    return ray.get_runtime_context().get_node_id()


def worker_description() -> str:
    """Which process on which machine the calling worker is, for error messages."""
    import ray

    node = ray.get_runtime_context().get_node_id()
    return f"worker {os.getpid()} on {ray.util.get_node_ip_address()}, node {node[:8]}"


def rlnav_cli() -> str:
    """The `rlnav` program a worker runs: $RLNAV_CLI, else `rlnav` on PATH."""
    return os.environ.get("RLNAV_CLI", "rlnav")
