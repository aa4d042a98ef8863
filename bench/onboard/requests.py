"""The queue of deferred replan requests: a request waits until the aircraft can stay on its
leg for the replan's latency; the most urgent one is served first, so an abort or a failure is
never dropped for a later ordinary request."""

from __future__ import annotations

from bench.onboard.records import ReplanRequest


class RequestQueue:
    """Requests not yet served, in arrival order."""

    def __init__(self) -> None:
        self._waiting: list[ReplanRequest] = []

    def __bool__(self) -> bool:
        return bool(self._waiting)

    def push(self, request: ReplanRequest) -> None:
        """Add a request."""
        self._waiting.append(request)

    def peek(self) -> ReplanRequest | None:
        """The request to serve next: highest priority, the latest among equals."""
        if not self._waiting:
            return None
        top = max(r.priority for r in self._waiting)
        return [r for r in self._waiting if r.priority == top][-1]

    def take(self) -> ReplanRequest:
        """Serve `peek()`; the others are answered by the same replan (it plans on the latest
        mission) and leave the queue with it."""
        request = self.peek()
        if request is None:
            raise IndexError("no replan request is waiting")
        self._waiting.clear()
        return request
