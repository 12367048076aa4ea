"""One writer per learner, and nobody behind dialogd's back.

dialogd holds the store's daemon lease for as long as it runs; a process that teaches a
learner in-process (or imports a log) first makes sure no dialogd serves the store, then
holds the learner's lease until it is done, renewing it as it goes. A second writer meets
the held lease before it writes anything and gets one line saying who has it.
"""

from __future__ import annotations

from types import TracebackType

from showme.service.store import EventStore, LeaseHeldError
from showme.service.store.leases import DAEMON_LEASE, learner_lease, this_process

LEASE_TTL_S = 15.0


def refuse_if_served(store: EventStore, doing: str) -> None:
    """`LeaseHeldError` when a live dialogd serves this store."""
    daemon = store.lease_holder(DAEMON_LEASE)
    if daemon is not None:
        raise LeaseHeldError(
            f"{daemon.rsplit(':', 1)[0]} serves this store: {doing} through it "
            "(showme teach without --in-process), or stop it first"
        )


class LearnerLease:
    """Hold `learner` for this process while a block runs (`with LearnerLease(...)`)."""

    def __init__(self, store: EventStore, learner: str) -> None:
        self.store, self.learner = store, learner
        self.name, self.holder = learner_lease(learner), this_process("teach")

    def renew(self) -> None:
        self._refuse(self.store.claim_lease(self.name, self.holder, LEASE_TTL_S))

    def _refuse(self, other: str | None) -> None:
        if other is not None and other != self.holder:
            raise LeaseHeldError(
                f"learner {self.learner!r} is being taught by {other.rsplit(':', 1)[0]}: "
                "wait for it to finish, or teach another learner"
            )

    def __enter__(self) -> LearnerLease:
        refuse_if_served(self.store, f"teach {self.learner!r}")
        self._refuse(self.store.lease_holder(self.name))  # a read: never waits on a writer
        self.renew()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.store.release_lease(self.name, self.holder)


class DaemonLease:
    """dialogd's hold on the store; refused while another live dialogd serves it."""

    def __init__(self, store: EventStore) -> None:
        self.store, self.holder = store, this_process("dialogd")

    def renew(self) -> None:
        other = self.store.claim_lease(DAEMON_LEASE, self.holder, LEASE_TTL_S)
        if other is not None:
            raise LeaseHeldError(
                f"{other.rsplit(':', 1)[0]} already serves this store: one dialogd per store"
            )

    def release(self) -> None:
        self.store.release_lease(DAEMON_LEASE, self.holder)

    def holds_learner(self, learner: str) -> str | None:
        """Another live process teaching `learner` in-process, if one is."""
        return self.store.lease_holder(learner_lease(learner))
