"""Which Host and Origin headers the web server answers (`clients/web/guard.py`), and
where it refuses to serve at all (`clients/web/command.py`)."""

from __future__ import annotations

import pytest

from showme.clients.web.command import exposure_refusal
from showme.clients.web.guard import guard_for, origin_of


def test_a_loopback_server_answers_its_loopback_names_and_nothing_else() -> None:
    guard = guard_for("127.0.0.1", 8080, tls=False)
    for host in ("127.0.0.1:8080", "localhost:8080", "[::1]:8080", "LOCALHOST:8080"):
        assert guard.refusal(host, None) is None, host
        origin = f"http://{host.lower()}"
        assert guard.refusal(host, origin) is None, origin
    for host in ("evil.example.com:8080", "127.0.0.1:8081", "127.0.0.1", "", None):
        refusal = guard.refusal(host, None)
        assert refusal and "is not this server" in refusal, host
    for origin in ("http://evil.example.com", "http://127.0.0.1:8081", "https://127.0.0.1:8080",
                   "null", "file://", "http://127.0.0.1.evil.example.com:8080"):  # fmt: skip
        refusal = guard.refusal("127.0.0.1:8080", origin)
        assert refusal and "may not use this server" in refusal, origin


def test_allowed_origins_and_default_ports() -> None:
    guard = guard_for("127.0.0.1", 8443, tls=True, allow_origins=["https://Lab.Example.org/"])
    assert guard.refusal("127.0.0.1:8443", "https://127.0.0.1:8443") is None
    assert guard.refusal("lab.example.org", "https://lab.example.org") is None  # a proxy's Host
    assert guard.refusal("127.0.0.1:8443", "https://lab.example.org:443") is None
    assert guard.refusal("127.0.0.1:8443", "http://lab.example.org") is not None
    assert guard_for("127.0.0.1", 80, tls=False).refusal("localhost", "http://localhost") is None
    with pytest.raises(ValueError, match="--allow-origin wants an origin"):
        guard_for("127.0.0.1", 8080, tls=False, allow_origins=["lab.example.org"])


def test_origins_read_one_way() -> None:
    assert origin_of("HTTP://Example.ORG:80/path") == "http://example.org"
    assert origin_of("https://[::1]:8443") == "https://[::1]:8443"
    assert origin_of("null") is None and origin_of("http://x:99999") is None


@pytest.mark.parametrize(
    ("host", "tls", "participants", "refused"),
    [
        ("127.0.0.1", False, False, None),
        ("localhost", False, False, None),
        ("::1", False, False, None),
        ("0.0.0.0", False, True, "without TLS"),
        ("10.0.0.2", True, False, "one identity for every browser"),
        ("lab.example.org", True, True, None),
    ],
)
def test_beyond_loopback_a_page_needs_tls_and_participant_links(
    host: str, tls: bool, participants: bool, refused: str | None
) -> None:
    refusal = exposure_refusal(host, 8080, tls=tls, participants=participants)
    assert (refusal is None) if refused is None else (refusal and refused in refusal)
