"""The link between leader and follower, both directions, and the rule each robot follows with it.

Timing of a period k at time t_k. The leader decides (sync), commands its base, solves its IK and
sends a `LeaderMessage` at t_k; the follower waits up to ``link_wait_s`` for it, then solves its
own IK for the newest message it holds. After the period the follower sends a `FollowerStatus`
at t_k+1; the leader waits up to ``link_wait_s`` for it before its next sync decision.

What each robot does with the newest message it holds, by its age a in control periods
(N = ``link_timeout_s`` in whole periods; for the leader, the periods since a new status came in,
however late: a link that is merely slow still lets the leader decide every period):

- a = 0 (the ideal link, or a delay within ``link_wait_s``): as in the paper, with this period's
  r̂_L and this period's sync decision.
- 1 <= a <= N, **doubt**: the leader repeats its last command (base and arm) and keeps its sync
  decision; the follower carries the leader's end effector ahead by a periods with that same
  command, the arm held (`leader_ee_ahead`), and keeps the last decision it got. The leader does
  exactly what the follower assumes, so a lost message costs nothing as long as the other
  direction fails with it (a burst on the channel) or the leader's command had not changed.
- a > N, **hold**: the leader stops its base and holds its arm, and its decision stops both (p does
  not advance); the follower stops its base and keeps the rod's length to the leader's end
  effector carried ahead N periods, where the leader then stands. In an outage of both directions
  the two ages are equal period by period (both sides send at the same instants and the medium's
  losses hit both, `RadioMedium`), so both doubt and both hold in the same periods and neither
  drives away from the other. The leader also holds when the follower reports it has missed the
  leader for more than N periods (its acknowledgement lag, plus the status's own period), so a
  failing downlink alone stops both within a period of each other. A hold longer than
  ``link_abort_s`` fails the trial with a reason; every hold and its end are logged as events.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Generic, NamedTuple, TypeVar

import numpy as np

from methods.conditions.condition_settings import ConditionLevels
from methods.conditions.condition_streams import condition_stream
from methods.conditions.link_channel import LinkChannel, RadioMedium
from methods.conditions.link_messages import FollowerStatus, LeaderMessage, leader_ee_ahead
from methods.quick_init import new_tuple
from methods.sync.sync_policy import SyncDecision

Payload = TypeVar("Payload")



class LinkView(NamedTuple, Generic[Payload]):
    """What one robot knows of the other at a moment.

    Attributes:
        message: The newest message held, or None.
        age_s: Now minus its send time in [s] (inf without one).
        periods: Its age in whole control periods.
        stale: Whether it is too old to act on (the robot holds).
    """

    message: Payload | None
    age_s: float
    periods: int
    stale: bool

    @property
    def fresh(self) -> bool:
        """Whether the message is this period's own."""
        return self.message is not None and self.periods == 0


class LeaderFollowerLink:
    """Both directions of the link, the hold rule, and the link's statistics.

    Args:
        levels: The scaled condition levels.
        dt_s: Control period in [s].
        seed: The trial's seed (each direction draws from its own named stream).
    """

    def __init__(self, levels: ConditionLevels, dt_s: float, seed: int) -> None:
        self.levels = levels
        self.dt_s = float(dt_s)
        self.ideal = levels.link_is_ideal(dt_s)
        outage = (levels.link_outage_start_s, levels.link_outage_s)
        self.medium = RadioMedium(
            levels.link_loss_rate, levels.link_burst_length, outage, condition_stream(seed, "link_medium")
        )
        down, up = condition_stream(seed, "link_leader_to_follower"), condition_stream(seed, "link_follower_to_leader")
        latency = (levels.link_delay_s, levels.link_jitter_s)
        self.downlink: LinkChannel[LeaderMessage] = LinkChannel(*latency, self.medium, down)
        self.uplink: LinkChannel[FollowerStatus] = LinkChannel(*latency, self.medium, up)
        self.hold_periods = int(math.floor(levels.link_timeout_s / self.dt_s + 1e-9))
        self._interval_s = levels.link_interval_s
        self._slack_s = 0.5 * self.dt_s  # half a period of slack against round-off in the send times
        self._wait_s = levels.link_wait_s
        # per side (0 leader, 1 follower): when its next message is due, and that time less the slack [s]
        self._next_send = [0.0, 0.0]
        self._due_s = [-self._slack_s, -self._slack_s]
        self._status_seq = -1
        self._quiet = 0
        self.max_age_s = 0.0
        self.predicted_steps = 0
        self.hold_steps = 0
        self.hold_events = 0
        self.longest_hold_s = 0.0
        self._hold_since: float | None = None

    # -- the leader's side ----------------------------------------------------------------------
    def leader_sends(self, time_s: float, message: LeaderMessage) -> None:
        """The leader's message of the period starting at ``time_s`` [s] (sent if one is due)."""
        if time_s >= self._due_s[0]:
            self._sent(0, time_s)
            self.downlink.send(time_s, message)

    def leader_view(self, time_s: float) -> LinkView[FollowerStatus]:
        """The follower's status as the leader holds it when deciding at ``time_s`` [s] (once a period).

        ``periods`` counts the periods since a new status last came in (0: one came this period,
        however late it was sent); ``stale`` also when the follower reports that it has missed the
        leader's messages for more than N periods, or that it holds.
        """
        uplink = self.uplink
        seq = uplink.receive(time_s + self._wait_s)
        n = self.hold_periods
        if seq < 0:
            return new_tuple(LinkView, (None, math.inf, n + 1, True))
        if seq != self._status_seq:
            self._status_seq, self._quiet = seq, 0
        else:
            self._quiet += 1
        status: FollowerStatus = uplink.newest_payload  # type: ignore[assignment]
        acknowledged = status.acknowledged_step
        lag = status.step - acknowledged if acknowledged >= 0 else n + 1
        if lag > 0:
            lag += 1  # the status is a period old: a follower still missing messages is one period further
        if status.holding and lag <= n:
            lag = n + 1
        quiet = self._quiet
        stale = quiet > n or lag > n
        periods = (lag if lag > quiet else quiet) if stale else quiet  # max(quiet, lag if stale else 0)
        age = time_s - uplink.newest_sent_s
        return new_tuple(LinkView, (status, age if age > 0.0 else 0.0, periods, stale))

    # -- the follower's side --------------------------------------------------------------------
    def follower_view(self, time_s: float) -> LinkView[LeaderMessage]:
        """The leader's newest message as the follower holds it when solving at ``time_s`` [s]."""
        downlink = self.downlink
        if downlink.receive(time_s + self._wait_s) < 0:
            return new_tuple(LinkView, (None, math.inf, self.hold_periods + 1, True))
        age = time_s - downlink.newest_sent_s
        if age <= 0.0:
            return new_tuple(LinkView, (downlink.newest_payload, 0.0, 0, False))
        periods = int(round(age / self.dt_s))
        stale = periods > self.hold_periods
        if age > self.max_age_s:
            self.max_age_s = age
        if periods > 0 and not stale:
            self.predicted_steps += 1
        return new_tuple(LinkView, (downlink.newest_payload, age, periods, stale))

    def follower_reports(self, time_s: float, status: FollowerStatus) -> None:
        """The follower's status after the period, sent at ``time_s`` [s] if one is due."""
        if time_s >= self._due_s[1]:
            self._sent(1, time_s)
            self.uplink.send(time_s, status)

    # -- holds ----------------------------------------------------------------------------------
    def note_hold(self, time_s: float, holding: bool) -> float:
        """Record whether either robot holds in the period at ``time_s`` [s]; return the hold's length [s]."""
        if not holding:
            self._hold_since = None
            return 0.0
        if self._hold_since is None:
            self._hold_since = time_s
            self.hold_events += 1
        self.hold_steps += 1
        length = time_s - self._hold_since + self.dt_s
        self.longest_hold_s = max(self.longest_hold_s, length)
        return length

    def hold_exceeds_abort(self, hold_s: float) -> bool:
        """Whether a hold of ``hold_s`` [s] is long enough to fail the trial."""
        return self.levels.link_abort_s > 0.0 and hold_s > self.levels.link_abort_s + 1e-9

    def metrics(self) -> dict[str, Any]:
        """The link's statistics: messages sent and lost each way, the oldest message used, the holds."""
        sent = self.downlink.sent + self.uplink.sent
        lost = self.downlink.lost + self.uplink.lost
        return {
            "link_messages_sent": sent,
            "link_messages_lost": lost,
            "link_loss_fraction": lost / sent if sent else 0.0,
            "link_leader_messages_lost": self.downlink.lost,
            "link_follower_messages_lost": self.uplink.lost,
            "link_max_latency_s": max(self.downlink.max_latency_s, self.uplink.max_latency_s),
            "link_max_age_s": self.max_age_s,
            "link_predicted_steps": self.predicted_steps,
            "link_hold_steps": self.hold_steps,
            "link_hold_events": self.hold_events,
            "link_longest_hold_s": self.longest_hold_s,
        }

    def _sent(self, side: int, time_s: float) -> None:
        """Side ``side`` sends at ``time_s`` [s]: its next message is due an interval later (or now, if late)."""
        due = self._next_send[side] + self._interval_s
        self._next_send[side] = due = due if due > time_s else time_s  # max(due, time_s)
        self._due_s[side] = due - self._slack_s


def hold_decision(decision: SyncDecision) -> SyncDecision:
    """``decision`` with both robots stopped (the leader waits for the link; p does not advance)."""
    return dataclasses.replace(decision, stopped=(True, True), advanced=False)


class FollowerInput(NamedTuple):
    """What the follower acts on in a period, from the newest leader message it holds.

    Attributes:
        decision: The sync decision to follow (the message's), or None without any message.
        leader_ee_world: (3,) where the follower takes the leader's end effector to be at the end
            of the period [m] (r̂_L, carried ahead for an old message), or None without any message.
        holding: Whether the follower holds: its base stands; its arm keeps the rod's length to
            ``leader_ee_world`` (the leader carried ahead N periods, where it then stands), or
            stays where it is without any message.
        acknowledged_step: The message's ``step`` (-1 without one), reported back to the leader.
    """

    decision: SyncDecision | None
    leader_ee_world: np.ndarray | None
    holding: bool
    acknowledged_step: int


def follower_input(view: LinkView[LeaderMessage], leader: int, dt_s: float, hold_periods: int) -> FollowerInput:
    """The follower's rule (module docstring) for the newest message ``view`` of robot ``leader``.

    Args:
        view: The follower's view of the downlink.
        leader: Index of the robot leading this period.
        dt_s: Control period in [s].
        hold_periods: N, the periods of doubt before a hold.
    """
    message = view.message
    if message is None or message.leader != leader:
        return new_tuple(FollowerInput, (None, None, True, -1 if message is None else message.step))
    # the leader repeats its command through N periods of doubt, then stands
    periods = view.periods
    ee = leader_ee_ahead(message, min(periods, hold_periods), dt_s)
    return new_tuple(FollowerInput, (message.decision, ee, view.stale, message.step))
