"""dialogd's store lease, renewed on its own thread.

Renewed by the command loop, the lease lapsed whenever one command ran longer than its
time to live, and a second writer could take the store meanwhile. Here it is renewed on a
schedule of its own, whatever the commands do; if it is ever found held by another
process, `on_lost` is called once, and dialogd stops serving (docs/wire.md).
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable

from showme.service.sessions.writers import DaemonLease
from showme.service.store import LeaseHeldError, StoreError

log = logging.getLogger("dialogd")
RENEW_S = 2.0
"""How often the lease is renewed: several times within its time to live."""


class LeaseKeeper:
    def __init__(
        self, lease: DaemonLease, on_lost: Callable[[str], None], every_s: float = RENEW_S
    ) -> None:
        self.lease, self.on_lost, self.every_s = lease, on_lost, every_s
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="lease", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.wait(self.every_s):
            try:
                self.lease.renew()
            except LeaseHeldError as error:
                self.on_lost(str(error))
                return
            except StoreError as error:  # a store that is busy now: the next renewal
                log.warning("could not renew the store lease: %s", error)

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5)
