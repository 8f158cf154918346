"""Shared fixtures of the Python test suite."""

import pathlib

import pytest

import mtran

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"


@pytest.fixture()
def ray_cluster():  # type: ignore[no-untyped-def]
    """A local Ray cluster of two CPUs for one test, shut down after it."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()


@pytest.fixture(scope="session")
def sim() -> mtran.Simulator:
    return mtran.Simulator(mtran.Robot.nine_module())


@pytest.fixture(scope="session")
def settled(sim: mtran.Simulator) -> mtran.State:
    return sim.settle()


@pytest.fixture()
def default_sigint():  # type: ignore[no-untyped-def]
    """Python's own Ctrl-C handler for one test (what a user at a prompt has), whatever an
    earlier test in the same worker left installed, put back after it."""
    import signal

    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, before)
