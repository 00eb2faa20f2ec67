"""The wireless link between the two robots: one shared medium, and each direction's latency.

A message sent at ``t`` arrives at ``t + link_delay_s + X``, X exponential with mean
``link_jitter_s`` (Wi-Fi latency is a floor plus a long tail), unless the medium loses it or it is
sent during the scheduled outage. The loss process is the medium's (`RadioMedium`): interference,
a fade or a roam hits both directions at once, so the messages both robots send at the same instant
share one Gilbert-Elliott state. Messages may overtake one another; a receiver keeps the newest by
sequence number, as a ROS 2 subscriber with depth 1 and ``KEEP_LAST`` does.
"""

from __future__ import annotations

import heapq
import math
from typing import Generic, NamedTuple, TypeVar

import numpy as np

from methods.conditions.gilbert_elliott_channel import GilbertElliottChannel

Payload = TypeVar("Payload")


class Delivered(NamedTuple, Generic[Payload]):
    """A message as the receiver holds it.

    Attributes:
        seq: Sequence number (0, 1, ... in the order sent).
        sent_s: When it was sent in [s].
        arrived_s: When it arrived in [s].
        payload: What it carries.
    """

    seq: int
    sent_s: float
    arrived_s: float
    payload: Payload


class RadioMedium:
    """The shared channel: one loss decision per send instant, whichever direction sends.

    Args:
        loss_rate: Long-run loss rate in [0, 1].
        burst_length: Mean burst length of the losses in send instants (>= 1).
        outage: (start [s], duration [s]) of a total outage; messages sent in it are lost.
        rng: The medium's random stream.
    """

    def __init__(self, loss_rate: float, burst_length: float, outage: tuple[float, float], rng: np.random.Generator):
        self.channel = GilbertElliottChannel(loss_rate, burst_length, rng)
        self.outage = (float(outage[0]), float(outage[1]))
        self._outage_end_s = self.outage[0] + self.outage[1] if self.outage[1] > 0.0 else -math.inf
        self._instant = -math.inf
        self._lost = False

    def lost(self, sent_s: float) -> bool:
        """Whether a message sent at ``sent_s`` [s] is lost (the channel advances once per instant)."""
        if abs(sent_s - self._instant) > 1e-9:
            self._instant = sent_s
            self._lost = self.channel.lost()  # drawn also in an outage, so the outage does not shift it
        return self._lost or self.outage[0] <= sent_s < self._outage_end_s


class LinkChannel(Generic[Payload]):
    """Messages in flight from one robot to the other, and the newest one that has arrived.

    The newest message is kept as plain attributes (``newest_seq``, ``newest_sent_s``,
    ``newest_payload``; -1, nan and None before any) that `receive` updates: the trial reads them
    every period without building a `Delivered`, which `newest` gives.

    Args:
        delay_s: Fixed one-way latency in [s].
        jitter_s: Mean of the exponential extra latency in [s].
        medium: The shared loss process.
        rng: This direction's random stream (its latencies).
    """

    def __init__(self, delay_s: float, jitter_s: float, medium: RadioMedium, rng: np.random.Generator) -> None:
        self.delay_s = float(delay_s)
        self.jitter_s = float(jitter_s)
        self.medium = medium
        self.rng = rng
        #: Heap of (arrival [s], seq, sent [s], payload): the earliest arrival first.
        self._in_flight: list[tuple[float, int, float, Payload]] = []
        self.newest_seq = -1
        self.newest_sent_s = math.nan
        self.newest_arrived_s = math.nan
        self.newest_payload: Payload | None = None
        self.sent = 0
        self.lost = 0
        self.delivered = 0
        self.max_latency_s = 0.0
        self._jitters: list[float] = []
        self._next_jitter = 0

    def send(self, sent_s: float, payload: Payload) -> bool:
        """Send ``payload`` at ``sent_s`` [s]; return whether it will arrive."""
        seq = self.sent
        self.sent = seq + 1
        if self.medium.lost(sent_s):
            self.lost += 1
            return False
        if self.jitter_s > 0.0:  # the next exponential extra latency, drawn in blocks (the same numbers as one by one)
            i = self._next_jitter
            if i >= len(self._jitters):
                self._jitters, i = self.rng.exponential(self.jitter_s, _BLOCK).tolist(), 0
            self._next_jitter = i + 1
            arrival = sent_s + (self.delay_s + self._jitters[i])
        else:
            arrival = sent_s + self.delay_s
        heapq.heappush(self._in_flight, (arrival, seq, sent_s, payload))
        return True

    def receive(self, now_s: float) -> int:
        """Take in every message arrived by ``now_s`` [s]; return the newest's sequence number (-1 before any)."""
        in_flight = self._in_flight
        while in_flight and in_flight[0][0] <= now_s:
            arrival, seq, sent_s, payload = heapq.heappop(in_flight)
            self.delivered += 1
            latency = arrival - sent_s
            if latency > self.max_latency_s:
                self.max_latency_s = latency
            if seq > self.newest_seq:
                self.newest_seq, self.newest_sent_s, self.newest_arrived_s = seq, sent_s, arrival
                self.newest_payload = payload
        return self.newest_seq

    def newest(self, now_s: float) -> Delivered[Payload] | None:
        """The newest message (by sequence number) that has arrived by ``now_s`` [s], or None."""
        if self.receive(now_s) < 0:
            return None
        return Delivered(self.newest_seq, self.newest_sent_s, self.newest_arrived_s, self.newest_payload)


#: Latencies drawn from a direction's stream at a time.
_BLOCK = 256
