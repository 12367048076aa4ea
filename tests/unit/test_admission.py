"""dialogd's queue is bounded in count, in bytes and per identity, and what is answered
frees its place."""

from __future__ import annotations

from showme.service.daemon.admission import Admission


def test_one_identity_cannot_take_the_whole_queue() -> None:
    admission = Admission(most=10, most_bytes=1 << 20, most_per_identity=3)
    assert [admission.admit("mallory", 10) for _ in range(3)] == [None] * 3
    refused = admission.admit("mallory", 10)
    assert refused is not None and "mallory has 3 commands waiting" in refused
    assert admission.admit("ada", 10) is None  # another identity is still taken in
    admission.done("mallory", 10)
    assert admission.admit("mallory", 10) is None
    assert admission.queued == 4


def test_the_queue_is_bounded_in_count_and_in_bytes() -> None:
    admission = Admission(most=2, most_bytes=100, most_per_identity=10)
    assert admission.admit("a", 60) is None
    assert admission.admit("b", 60) is not None  # 120 bytes would wait
    assert admission.admit("b", 40) is None
    assert admission.admit("c", 0) is not None  # two are waiting already
    admission.done("a", 60)
    admission.done("b", 40)
    assert admission.queued == 0
    assert admission.admit("c", 100) is None
