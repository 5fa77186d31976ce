"""Shared helpers of the tests of the Python package proloop."""

import pathlib
import subprocess

import pytest

TOP = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def prolog():
    """Runs a goal of library(proloop/cell) in SWI-Prolog; what it prints."""

    def run(goal):
        result = subprocess.run(
            ["swipl", "-q", "-p", f"library={TOP / 'prolog'}", "-g", "use_module(library(proloop/cell))",
             "-g", goal, "-t", "halt"],
            capture_output=True, text=True, timeout=120, check=True,
        )
        return result.stdout

    return run
