"""Shared fixtures of the Python test suite."""

import pathlib

import pytest

import mtran

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"


@pytest.fixture(scope="session")
def sim() -> mtran.Simulator:
    return mtran.Simulator(mtran.Robot.nine_module())


@pytest.fixture(scope="session")
def settled(sim: mtran.Simulator) -> mtran.State:
    return sim.settle()
