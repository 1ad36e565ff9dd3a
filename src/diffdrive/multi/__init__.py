"""Several robots in one world: teams, their compiled loop and the laws that use the others.

A :class:`Team` is a tuple of :class:`~diffdrive.sim.Scenario` sharing one world and clock;
:func:`simulate_team` runs it (robots are moving discs to each other: range sensors see
them, contacts stop or are logged, ``min_clearance`` counts them) and
:func:`simulate_teams` runs a batch of team worlds in parallel. The laws ``formation``
(leader-follower, l-psi) and ``orca`` (reciprocal avoidance) read the team block
(:mod:`diffdrive.multi.block`).
"""

from __future__ import annotations

from .team import MAX_CONTACTS, Team, TeamResult, member_seed, simulate_team, simulate_teams

__all__ = ["MAX_CONTACTS", "Team", "TeamResult", "member_seed", "simulate_team", "simulate_teams"]
