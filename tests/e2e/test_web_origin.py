"""The web server answers only its own pages: real dialogd, real `showme web`, a real
Chromium page served from another origin (another port), and a `websockets` client that
says it comes from elsewhere or names another host. Each is refused at the door, and the
store dialogd writes holds no event afterwards; the server's own page still works."""

from __future__ import annotations

import http.client
import json
import socket
import subprocess
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest
from conftest import Processes, until
from test_web_teacher import chromium, open_page, start_web  # noqa: F401  (the fixture)
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from showme.service.store import open_store
from showme.stack import free_port, showme_cmd

EVIL_PAGE = """<!doctype html><html lang="en"><head><title>evil</title></head><body><script>
window.result = {opened: false, messages: [], closed: false};
const socket = new WebSocket("%(ws)s");
socket.onopen = () => {
  window.result.opened = true;
  socket.send(JSON.stringify({op: "list"}));
  socket.send(JSON.stringify({op: "start", learner: "stolen", game: "connect4"}));
};
socket.onmessage = (event) => window.result.messages.push(JSON.parse(event.data).kind);
socket.onclose = () => { window.result.closed = true; };
fetch("%(http)s", {method: "POST", mode: "no-cors", body: "x"}).catch(() => {});
</script></body></html>"""


@pytest.fixture
def evil_site(request: Any) -> Iterator[tuple[int, list[str]]]:
    """A page on another port of this machine; `pages` is filled in before it is opened."""
    pages: list[str] = []

    class Handler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:
            body = pages[0].encode()
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *_: Any) -> None:
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield server.server_address[1], pages
    server.shutdown()
    server.server_close()


def events_in(db: Path) -> int:
    return len(open_store(f"sqlite:///{db}").read_all())


def test_a_page_from_another_origin_and_a_forged_host_are_refused_and_write_nothing(
    procs: Processes,
    chromium: Any,  # noqa: F811
    evil_site: tuple[int, list[str]],
    tmp_path: Path,
) -> None:
    db = tmp_path / "study.db"
    procs.dialogd("--no-robot", "--db", f"sqlite:///{db}")
    url = start_web(procs)
    port = int(url.rstrip("/").rsplit(":", 1)[1])
    ws = url.replace("http://", "ws://") + "ws"

    evil_port, pages = evil_site
    pages.append(EVIL_PAGE % {"ws": ws, "http": url})
    page = chromium.new_page()
    page.goto(f"http://127.0.0.1:{evil_port}/")
    page.wait_for_function("window.result && window.result.closed", timeout=20_000)
    result = page.evaluate("window.result")
    assert result == {"opened": False, "messages": [], "closed": True}, result
    page.close()

    with pytest.raises(InvalidStatus) as refused:
        connect(ws, origin="http://evil.example.com", open_timeout=10)  # type: ignore[arg-type]
    assert refused.value.response.status_code == 403
    assert b"may not use this server" in refused.value.response.body

    # DNS rebinding: a name that resolves here, sent as the Host of the handshake.
    with (
        socket.create_connection(("127.0.0.1", port)) as raw,
        pytest.raises(InvalidStatus) as rebound,
    ):
        connect(f"ws://evil.example.com:{port}/ws", sock=raw, open_timeout=10)
    assert rebound.value.response.status_code == 403
    assert b"is not this server" in rebound.value.response.body

    plain = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    plain.request("GET", "/", headers={"Host": f"evil.example.com:{port}"})
    answer = plain.getresponse()
    assert answer.status == 403 and b"DNS rebinding" in answer.read()
    plain.close()

    assert events_in(db) == 0  # nothing of all that reached dialogd

    # The server's own page, and a client that sends no Origin, are served as before.
    own = open_page(chromium, url)
    own.close()
    with connect(ws, open_timeout=10) as client:
        client.send(json.dumps({"op": "start", "learner": "ada", "game": "connect4"}))
        while json.loads(client.recv(timeout=30))["kind"] != "started":
            pass
    assert events_in(db) > 0


def web_exit(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        showme_cmd("web", "--connect", "tcp/127.0.0.1:1", *args),
        capture_output=True,
        text=True,
        timeout=60,
        stdin=subprocess.DEVNULL,
    )


def test_beyond_loopback_the_page_is_refused_without_tls_and_participant_links(
    tmp_path: Path,
) -> None:
    port = free_port()
    plain = web_exit("--http", f"0.0.0.0:{port}")
    assert plain.returncode == 2, plain
    line = plain.stderr.strip()
    assert "\n" not in line and "beyond loopback without TLS" in line and "Traceback" not in line
    cert, key = tmp_path / "cert.pem", tmp_path / "key.pem"
    cert.write_text("x")
    key.write_text("x")
    tls = web_exit("--http", f"0.0.0.0:{port}", "--tls-cert", str(cert), "--tls-key", str(key))
    assert tls.returncode == 2 and "one identity for every browser" in tls.stderr, tls
    half = web_exit("--tls-cert", str(cert))
    assert half.returncode == 2 and "go together" in half.stderr, half
    bad = web_exit("--allow-origin", "evil.example.com")
    assert bad.returncode == 2 and "--allow-origin wants an origin" in bad.stderr, bad


def test_on_a_trusted_network_the_page_is_served_beyond_loopback(procs: Processes) -> None:
    port = free_port()
    procs.start(
        "web",
        showme_cmd(
            "web", "--connect", procs.endpoint, "--http", f"0.0.0.0:{port}", "--trusted-network"
        ),
    )

    def status() -> int | None:
        try:
            connection = http.client.HTTPConnection("127.0.0.1", port, timeout=2)
            connection.request("GET", "/")
            return connection.getresponse().status
        except OSError:
            return None

    assert until(status, what="the web server on every address") == 200
