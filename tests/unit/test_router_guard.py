"""A router beyond loopback speaks TLS with client certificates and runs the ACL, or it
does not start: over plain TCP any host that reaches it could claim any identity."""

from __future__ import annotations

import pytest

from showme.clients.cli.router import on_loopback, router_refusal


@pytest.mark.parametrize(
    "endpoint",
    [
        "tcp/127.0.0.1:7447",
        "tcp/127.0.0.2:0",
        "tcp/localhost:7447",
        "tcp/[::1]:7447",
        "tls/127.0.0.1:7447#iface=lo",
        "unixsock-stream//tmp/showme.sock",
    ],
)
def test_loopback_endpoints(endpoint: str) -> None:
    assert on_loopback(endpoint)


@pytest.mark.parametrize(
    "endpoint",
    [
        "tcp/0.0.0.0:7447",
        "tcp/[::]:7447",
        "tcp/10.0.0.2:7447",
        "tls/showme-router:7447",
        "udp/192.168.1.4:7447",
        "tcp/127.example.org:7447",
    ],
)
def test_endpoints_beyond_loopback(endpoint: str) -> None:
    assert not on_loopback(endpoint)


def test_loopback_needs_nothing() -> None:
    assert router_refusal(["tcp/127.0.0.1:7447"], mtls=False, acl=False) is None


def test_beyond_loopback_needs_tls_client_certificates_and_the_acl() -> None:
    plain = router_refusal(["tcp/127.0.0.1:1", "tcp/0.0.0.0:7447"], mtls=True, acl=True)
    assert plain == "tcp/0.0.0.0:7447 listens beyond loopback without TLS"
    no_mtls = router_refusal(["tls/0.0.0.0:7447"], mtls=False, acl=True)
    assert no_mtls is not None and "client certificates" in no_mtls
    no_acl = router_refusal(["tls/0.0.0.0:7447"], mtls=True, acl=False)
    assert no_acl is not None and "access control" in no_acl
    assert router_refusal(["tls/0.0.0.0:7447"], mtls=True, acl=True) is None
