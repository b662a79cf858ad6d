"""The outcome of one integration: a :class:`Status` with a message.

A failed or unfinished integration is a status, never an exception and never a
number that passes for a landing (Browning (1963) kept integrating through rebounds;
the time and step limits are the package's). The codes are stored in the tables. The
compiled code works with the members (numba compiles an ``IntEnum`` member to its
integer); where a code crosses into Python as an integer (the batch kernels' output
arrays, the one-point kernel's result), :data:`STATUSES` turns it into its member.
"""

from __future__ import annotations

import enum


class Status(enum.IntEnum):
    """Outcome of one integration. Codes are stored in the tables."""

    LANDED = 0
    LANDED_AFTER_BOUNCE = 1
    NOT_LANDED = 2
    STEP_LIMIT = 3
    STEP_FAILURE = 4
    SEALED_REBOUND = 5

    @property
    def message(self) -> str:
        """Human-readable meaning of the status."""
        return _MESSAGES[self]

    @property
    def landed(self) -> bool:
        """True when the load reached the ground and N, sigma, T1 are defined."""
        return self in (Status.LANDED, Status.LANDED_AFTER_BOUNCE)


_MESSAGES = {
    Status.LANDED: "the load reached the ground in one stroke",
    Status.LANDED_AFTER_BOUNCE: "the load came to rest and rebounded before it reached the ground",
    Status.NOT_LANDED: "the load had not reached the ground at the time limit",
    Status.STEP_LIMIT: "the integration exceeded its step limit",
    Status.STEP_FAILURE: "the step size fell below its floor (stiff or non-finite state)",
    Status.SEALED_REBOUND: (
        "the bag was sealed (no orifice, or the patch had not burst) and threw the load "
        "back up; a sealed bag is an adiabatic spring, so every later compression "
        "repeats this one and the load never lands"
    ),
}

#: The members by code, ``STATUSES[code] is Status(code)``: the codes run 0, 1, 2, ...,
#: and an indexed tuple costs a small part of the enum's own lookup (the inversions'
#: inner loops turn thousands of codes into members).
STATUSES: tuple[Status, ...] = tuple(sorted(Status))
