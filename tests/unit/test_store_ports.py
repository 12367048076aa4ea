"""The store's ports stay small: code asks for one of them, and an adapter provides all."""

from __future__ import annotations

import inspect

from showme.service.store import port
from showme.service.store.memory import InMemoryEventStore
from showme.service.store.sql import SqlAlchemyEventStore

PORTS = (port.Recorder, port.SessionsView, port.Archive, port.Leases)


def _abstract(cls: type) -> set[str]:
    """The abstract methods `cls` itself declares."""
    return {n for n, v in vars(cls).items() if getattr(v, "__isabstractmethod__", False)}


def test_each_port_has_at_most_six_methods_and_none_is_in_two() -> None:
    methods = [_abstract(p) for p in PORTS]
    assert all(0 < len(m) <= 6 for m in methods), {
        p.__name__: len(m) for p, m in zip(PORTS, methods, strict=True)
    }
    assert len(set().union(*methods)) == sum(len(m) for m in methods)


def test_the_whole_store_is_the_ports_and_close() -> None:
    assert port.EventStore.__bases__ == PORTS
    assert _abstract(port.EventStore) == {"close"}
    every = set().union(*(_abstract(p) for p in PORTS)) | {"close"}
    assert port.EventStore.__abstractmethods__ == every
    for adapter in (InMemoryEventStore, SqlAlchemyEventStore):
        assert not inspect.isabstract(adapter) and issubclass(adapter, port.EventStore)
