"""Leases: a name held by one live process at a time, kept in the store itself.

dialogd holds `dialogd` for as long as it serves a store, so a client that would write
behind its back (`import`, `teach --in-process --learner`) refuses in one line; a process
teaching a learner holds `learner:NAME`, so a second writer gets the conflict before it
writes anything. A lease is renewed while its holder lives and lapses at `expires_at`;
a holder on this host whose process is gone (a SIGKILL) frees it at once, so a restarted
daemon does not wait out the lapse.
"""

from __future__ import annotations

import os
import socket
import uuid
from datetime import datetime, timedelta

from sqlalchemy import Connection, delete, insert, select, update

from showme.service.store import tables as t

DAEMON_LEASE = "dialogd"


def learner_lease(learner: str) -> str:
    return f"learner:{learner}"


def this_process(role: str) -> str:
    """A holder name that says who it is and lets this host see whether it still runs."""
    return f"{role}@{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:6]}"


def holder_is_gone(holder: str) -> bool:
    """True when the holder ran on this host and its process no longer exists."""
    _, _, where = holder.partition("@")
    host, _, rest = where.partition(":")
    pid = rest.partition(":")[0]
    if host != socket.gethostname() or not pid.isdigit():
        return False
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


def live_holder(conn: Connection, name: str, now: datetime) -> str | None:
    row = conn.execute(select(t.leases).where(t.leases.c.name == name)).first()
    if row is None:
        return None
    expires = row.expires_at if row.expires_at.tzinfo else row.expires_at.replace(tzinfo=now.tzinfo)
    if expires <= now or holder_is_gone(row.holder):
        return None
    return str(row.holder)


def claim(conn: Connection, name: str, holder: str, ttl_s: float, now: datetime) -> str | None:
    """Take or renew the lease (inside the caller's write transaction); None on success,
    else the live holder that has it."""
    current = live_holder(conn, name, now)
    if current is not None and current != holder:
        return current
    expires = now + timedelta(seconds=ttl_s)
    where = t.leases.c.name == name
    if conn.execute(
        update(t.leases).where(where).values(holder=holder, expires_at=expires)
    ).rowcount:
        return None
    conn.execute(insert(t.leases).values(name=name, holder=holder, expires_at=expires))
    return None


def release(conn: Connection, name: str, holder: str) -> None:
    conn.execute(delete(t.leases).where(t.leases.c.name == name, t.leases.c.holder == holder))
