"""PROLoop's native core from Python.

The Rust core of PROLoop, the robot programming system whose Prolog side
is the SWI-Prolog pack ``proloop``, without Prolog:

- the kinematics of the Mitsubishi Movemaster RV-M1: ``rvm1_forward``,
  ``rvm1_backward``, ``rvm1_backward_batch`` (numpy N×5 in and out) and the
  geometry in force, ``rvm1_geometry`` and ``rvm1_set_geometry``;
- ``Cell``, the simulated working cell: RV-M1 arms driven by Movemaster
  command strings, conveyors, barcode readers and workpieces in a physics
  world, several arms at once from several threads;
- ``Network``, the timing model of a network of T800 transputers.

Angles are in degrees, lengths in millimetres, times in seconds. Bad
input raises ``TypeError``, ``ValueError``, ``KeyError`` (an unknown arm,
reader or conveyor), ``IndexError`` (a node outside the network) or
``OSError``, with the messages the Prolog library gives.
"""

from importlib.metadata import PackageNotFoundError, version

from ._native import (
    Cell,
    Network,
    rvm1_backward,
    rvm1_backward_batch,
    rvm1_forward,
    rvm1_geometry,
    rvm1_set_geometry,
)

try:
    __version__ = version("proloop")
except PackageNotFoundError:  # imported from a source tree, not installed
    __version__ = "unknown"

__all__ = [
    "Cell",
    "Network",
    "rvm1_backward",
    "rvm1_backward_batch",
    "rvm1_forward",
    "rvm1_geometry",
    "rvm1_set_geometry",
]
