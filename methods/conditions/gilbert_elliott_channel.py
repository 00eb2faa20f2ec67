"""Losses that come in bursts: the two-state Gilbert-Elliott channel (Gilbert's simple form).

In the good state a message gets through, in the bad state it is lost. From good the channel turns
bad with probability p per message, from bad it recovers with r. The mean burst (run of losses)
is 1 / r messages and the long-run loss rate p / (p + r), so the two published figures of a link,
its loss rate q and its mean burst length B, fix r = 1 / B and p = q r / (1 - q). With B = 1 the
losses are as near independent as a two-state chain allows (no loss ever follows a loss: a burst
of exactly one). Where q is too high for B (p would exceed 1) p is clipped to 1 and the channel
loses B / (B + 1) of the messages, its most.
"""

from __future__ import annotations

import numpy as np

from methods.errors import ConfigError, check_in_range


class GilbertElliottChannel:
    """Decides, message by message, whether each is lost.

    Args:
        loss_rate: Long-run fraction of messages lost, in [0, 1].
        burst_length: Mean number of consecutive losses, >= 1.
        rng: The channel's own random stream.
    """

    def __init__(self, loss_rate: float, burst_length: float, rng: np.random.Generator) -> None:
        self.loss_rate = check_in_range("link_loss_rate", loss_rate, 0.0, 1.0)
        if not burst_length >= 1.0:
            raise ConfigError("link_burst_length", f"must be >= 1, got {burst_length!r}")
        self.burst_length = float(burst_length)
        self.rng = rng
        self.recover = 1.0 / self.burst_length
        if self.loss_rate >= 1.0:
            self.fail = 1.0
            self.recover = 0.0
        else:
            self.fail = min(1.0, self.loss_rate * self.recover / (1.0 - self.loss_rate))
        # start from the stationary law so the first messages are as likely lost as any others
        stationary_bad = self.fail / (self.fail + self.recover) if self.fail + self.recover > 0 else 0.0
        self.bad = bool(self.loss_rate > 0.0 and rng.random() < stationary_bad)
        self._uniforms: list[float] = []
        self._next = 0

    def lost(self) -> bool:
        """Whether the next message is lost (advances the channel by one message)."""
        if self.loss_rate == 0.0:
            return False
        lost = self.bad
        i = self._next
        if i >= len(self._uniforms):  # drawn in blocks: the same numbers as one by one
            self._uniforms, i = self.rng.random(_BLOCK).tolist(), 0
        self._next = i + 1
        u = self._uniforms[i]
        self.bad = (u >= self.recover) if self.bad else (u < self.fail)
        return lost


#: Uniforms drawn from the channel's stream at a time.
_BLOCK = 256
