"""Games at robotd's board: robotd as its own process (PyBullet Baxter, camera, OpenCV)
over Zenoh on loopback; the robot's discs by the arm, the opponent's by hand, every move
the one the camera saw. And, on the in-memory board, a slipping hand: the move that
counts is where the disc landed, not where it was meant to go."""

from __future__ import annotations

import pytest

from showme.bus import Bus, wait_alive, zenoh_config
from showme.clients.simulated.games import RecordedPlay
from showme.clients.simulated.sessions import run_session
from showme.clients.teachers.robot_table import RobotTable
from showme.robotd.wire_adapter import SymbolicBackend
from showme.schema.events import MovePlayed
from showme.schema.game import CONNECT4
from showme.service.daemon.robot_remote import RemoteRobot
from showme.service.play.players import RandomPlayer
from showme.service.play.position import MoveRules
from showme.service.store.memory import InMemoryEventStore
from showme.stack import running_stack


def _replayed_tops(moves: list[int]) -> dict[int, str]:
    tops: dict[int, str] = {}
    for ply, column in enumerate(moves):
        row = sum(1 for cell in tops if cell % 7 == column)
        tops[row * 7 + column] = "YR"[ply % 2]
    return tops


def _recorded(robot_table: RobotTable) -> RecordedPlay:
    store = InMemoryEventStore()
    run_session("connect4", "best", 1, learner="robot", store=store)
    rules = MoveRules(CONNECT4)
    play = RecordedPlay(store, "robot", CONNECT4, "random", RandomPlayer("random", rules), 2, 4)
    play.board_side = robot_table
    return play


@pytest.mark.slow
def test_baxter_plays_a_game_that_the_camera_reads_move_by_move() -> None:
    with running_stack(dialogd_args=["--db", "memory:"]) as stack:
        bus = Bus.open(zenoh_config(connect=[stack.endpoint]))
        try:
            assert wait_alive(bus, bus.keys.alive("robotd"), 120)
            robot = RemoteRobot(bus)
            table = RobotTable(robot, MoveRules(CONNECT4))
            result = _recorded(table).play(1)
            final = robot.observe()
        finally:
            bus.close()
    record = result.records[0]
    assert robot.source == "camera"
    assert record.result == "robot" and record.illegal is None
    assert final.tops() == _replayed_tops(record.moves)


class SlippingHand(SymbolicBackend):
    """The teacher's hand drops every disc one column to the right of where it aimed
    (when there is one); Baxter's arm is exact."""

    slips = 0

    def place(self, column: int, piece: str, by: str = "hand") -> int | None:
        if by == "hand" and column < 6 and not self.board.cells[5 * 7 + column + 1]:
            column += 1
            self.slips += 1
        return super().place(column, piece, by)


def test_the_move_that_counts_is_the_one_the_camera_saw() -> None:
    robot = SlippingHand()
    play = _recorded(RobotTable(robot, MoveRules(CONNECT4)))
    result = play.play(2)
    moves = [r.event for r in play.store.read("robot") if isinstance(r.event, MovePlayed)]
    slipped = [m for m in moves if m.aimed is not None]
    assert len(slipped) == robot.slips and all(m.by == "opponent" for m in slipped)
    assert all(m.cell % 7 == m.aimed % 7 + 1 for m in slipped if m.aimed is not None)
    for record in result.records:
        assert record.illegal is None
    assert robot.slips > 0
    assert robot.observe().tops() == _replayed_tops(result.records[-1].moves)
