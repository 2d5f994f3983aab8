"""Messages a subscription has received but the executor has not handed to its callback yet."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from rclpy.subscription import Subscription


def take_queued(subscription: Subscription) -> Iterator[tuple[Any, Any]]:
    """Take ``(message, info)`` from ``subscription``'s queue until it is empty.

    A node that decides from wall time that a producer has gone quiet must first look at what
    is queued: after its own process stalled, rclpy's executor runs a due timer before the
    subscriptions that became ready meanwhile (the pool closed a demonstration on its 1 s grace
    with 638 of its frames still queued).
    """
    while True:
        with subscription.handle:
            taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
        if taken is None:
            return
        yield taken
