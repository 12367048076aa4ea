"""Participant tokens: what a valid one grants, and every way a bad one is refused."""

from __future__ import annotations

import base64
import hashlib
import hmac
import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from showme.clients.web.tokens import Grant, TokenRefused, check_token, sign_token

SECRET = bytes(range(32))
OTHER_SECRET = bytes(range(1, 33))
NOW = 1_800_000_000
ADA = Grant(study="pilot", role="participant", participant="p01", expires=NOW + 3600)


def _refusal(token: str, *, secret: bytes = SECRET, now: float = NOW, study: str = "pilot") -> str:
    with pytest.raises(TokenRefused) as refused:
        check_token(secret, token, now=now, study=study)
    return refused.value.reason


def _b64(data: bytes) -> str:
    return base64.urlsafe_b64encode(data).rstrip(b"=").decode()


def test_a_valid_token_grants_exactly_what_was_signed() -> None:
    assert check_token(SECRET, sign_token(SECRET, ADA), now=NOW, study="pilot") == ADA
    lead = Grant(study="pilot", role="experimenter", participant=None, expires=NOW + 60)
    assert check_token(SECRET, sign_token(SECRET, lead), now=NOW, study="pilot") == lead


def test_another_secret_is_a_forgery() -> None:
    assert _refusal(sign_token(OTHER_SECRET, ADA)) == "forged"


def test_a_payload_changed_to_another_participant_is_refused() -> None:
    payload, signature = sign_token(SECRET, ADA).split(".")
    body = json.loads(base64.urlsafe_b64decode(payload + "=="))
    body["participant"] = "p02"
    changed = _b64(json.dumps(body, separators=(",", ":"), sort_keys=True).encode())
    assert _refusal(f"{changed}.{signature}") == "forged"


def test_a_signature_made_without_the_context_is_refused() -> None:
    """HMAC of the bare payload under the right secret: the context prefix is part of it."""
    payload = sign_token(SECRET, ADA).split(".")[0]
    bare = hmac.new(SECRET, payload.encode(), hashlib.sha256).digest()
    assert _refusal(f"{payload}.{_b64(bare)}") == "forged"


def test_expired_at_its_expiry_and_after() -> None:
    token = sign_token(SECRET, ADA)
    assert check_token(SECRET, token, now=ADA.expires - 0.5, study="pilot") == ADA
    assert _refusal(token, now=ADA.expires) == "expired"
    assert _refusal(token, now=ADA.expires + 86400) == "expired"


def test_a_token_of_another_study_opens_nothing_here() -> None:
    assert _refusal(sign_token(SECRET, ADA), study="main-study") == "other_study"


@pytest.mark.parametrize("token", ["", ".", "abc", "abc.", ".abc", "a.b.c", "é.é", "abc.$$$"])
def test_what_is_not_a_token_is_malformed_or_forged(token: str) -> None:
    assert _refusal(token) in ("malformed", "forged")


def test_a_correctly_signed_payload_that_does_not_read_is_malformed() -> None:
    """Signed with the right secret (as only the server can), but not a grant."""
    payload = _b64(b'{"v": 1, "study": "pilot"}')
    signature = hmac.new(SECRET, b"showme study token v1\n" + payload.encode(), hashlib.sha256)
    assert _refusal(f"{payload}.{_b64(signature.digest())}") == "malformed"


@given(st.integers(min_value=0), st.sampled_from("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghij0123-_"))
def test_any_one_character_changed_is_refused(where: int, new: str) -> None:
    token = sign_token(SECRET, ADA)
    at = where % len(token)
    if token[at] == new or token[at] == ".":
        return
    changed = token[:at] + new + token[at + 1 :]
    assert _refusal(changed) in ("malformed", "forged")


def test_bad_grants_and_short_secrets_are_not_signed() -> None:
    with pytest.raises(ValueError, match="at least 32 bytes"):
        sign_token(b"short", ADA)
    with pytest.raises(ValueError, match="names the participant"):
        sign_token(SECRET, Grant(study="pilot", role="participant", participant=None, expires=1))
    with pytest.raises(ValueError, match="not a name"):
        sign_token(SECRET, Grant(study="a b", role="participant", participant="p1", expires=1))
