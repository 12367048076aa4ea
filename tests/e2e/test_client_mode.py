"""Teachers on one host connect to dialogd in Zenoh client mode: N teachers hold N
connections, all to dialogd, and none to each other (as peers, gossip linked every pair).
The sockets are counted from /proc, as `showme bench load` counts them."""

from __future__ import annotations

import sys
import time

import pexpect
from conftest import Processes

from showme.bus import Bus, wait_alive
from showme.clients.bench.load import established_sockets

TEACHERS = 4
TERMINAL = {"NO_COLOR": "1", "TERM": "dumb"}


def test_teachers_hold_one_connection_each_and_none_to_each_other(
    procs: Processes, client: Bus
) -> None:
    dialogd = procs.dialogd("--no-robot")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    before = established_sockets([dialogd.pid])  # the test's own client: one link
    teachers = []
    for index in range(TEACHERS):
        argv = ["-m", "showme.clients.cli", "teacher", "--connect", procs.endpoint,
                "--learner", f"c{index}", "--game", "tictactoe"]  # fmt: skip
        teachers.append(pexpect.spawn(sys.executable, argv, encoding="utf-8", timeout=60,
                                      dimensions=(50, 160), env=TERMINAL))  # fmt: skip
    try:
        for child in teachers:
            child.expect("press a key")  # each is teaching, its question on the screen
        time.sleep(2.0)  # time for gossip to link peers, were they peers
        pids = [child.pid for child in teachers]
        assert established_sockets(pids) == TEACHERS  # one socket each
        assert established_sockets([dialogd.pid]) == before + TEACHERS  # ...and it is to dialogd
    finally:
        for child in teachers:
            child.close(force=True)
