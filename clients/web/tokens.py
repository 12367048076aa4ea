"""Participant tokens: who may open which study's learners, until when, signed by the server.

A token is `<payload>.<signature>`, both base64url without padding: the payload is the
JSON `{"v": 1, "study": ..., "role": ..., "participant": ..., "exp": ...}` (`exp` in whole
seconds since the epoch), the signature HMAC-SHA256 of the payload text under the server's
secret, with a context prefix so a token is never a valid signature of anything else. A
check refuses, with its reason, a token that is malformed, signed with another secret or
changed after signing (one and the same to HMAC: `forged`), expired, or for another study.
Pure: the time comes in as an argument, the secret is made and kept by the server.
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import hmac
import json
from dataclasses import dataclass
from typing import Any, Literal

from showme.schema.keys import NAME_PATTERN

Role = Literal["participant", "experimenter"]
_CONTEXT = b"showme study token v1\n"
_VERSION = 1
MIN_SECRET_BYTES = 32
Refusal = Literal["malformed", "forged", "expired", "other_study"]


class TokenRefused(ValueError):
    """A token that opens nothing; `reason` is one of `Refusal`, the message says it in words."""

    def __init__(self, reason: Refusal, message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class Grant:
    """What a valid token lets its bearer do: one participant's learners of one study, or
    (role experimenter, no participant) every participant's progress in it."""

    study: str
    role: Role
    participant: str | None
    expires: int


def sign_token(secret: bytes, grant: Grant) -> str:
    """The token for `grant`, signed with `secret` (at least 32 bytes)."""
    _check_secret(secret)
    _check_grant(grant)
    body = {
        "v": _VERSION,
        "study": grant.study,
        "role": grant.role,
        "participant": grant.participant,
        "exp": grant.expires,
    }
    payload = _encode(json.dumps(body, separators=(",", ":"), sort_keys=True).encode())
    return f"{payload}.{_encode(_signature(secret, payload))}"


def check_token(secret: bytes, token: str, *, now: float, study: str) -> Grant:
    """The grant of a token signed with `secret` for `study` that has not expired at `now`;
    TokenRefused otherwise. The signature is checked before anything in the payload is read."""
    _check_secret(secret)
    payload, dot, signature = token.partition(".")
    if not dot or not payload or not signature or not token.isascii():
        raise TokenRefused("malformed", "not a study token (no payload and signature)")
    try:
        given = _decode(signature)
    except ValueError:
        raise TokenRefused("malformed", "not a study token (signature not base64url)") from None
    if not hmac.compare_digest(given, _signature(secret, payload)):
        raise TokenRefused("forged", "the token's signature does not match: forged or changed")
    grant = _grant(payload)
    if grant.study != study:
        raise TokenRefused("other_study", f"the token is for study {grant.study!r}, not {study!r}")
    if now >= grant.expires:
        raise TokenRefused("expired", f"the token expired at {grant.expires} (now {int(now)})")
    return grant


def _grant(payload: str) -> Grant:
    """The payload of a correctly signed token: only a token signed with a bad server
    release could fail here, and it is refused as malformed, not trusted in part."""
    try:
        body: Any = json.loads(_decode(payload))
        if body.get("v") != _VERSION:
            raise ValueError(f"version {body.get('v')!r}")
        grant = Grant(
            study=body["study"],
            role=body["role"],
            participant=body["participant"],
            expires=body["exp"],
        )
        _check_grant(grant)
    except (ValueError, KeyError, TypeError, AttributeError) as error:
        raise TokenRefused("malformed", f"the token's content does not read ({error})") from None
    return grant


def _check_grant(grant: Grant) -> None:
    if not isinstance(grant.study, str) or not NAME_PATTERN.fullmatch(grant.study):
        raise ValueError(f"study {grant.study!r} is not a name")
    if grant.role not in ("participant", "experimenter"):
        raise ValueError(f"role {grant.role!r} is neither participant nor experimenter")
    if (grant.role == "participant") != isinstance(grant.participant, str):
        raise ValueError("a participant's token names the participant, an experimenter's none")
    if grant.participant is not None and not NAME_PATTERN.fullmatch(grant.participant):
        raise ValueError(f"participant {grant.participant!r} is not a name")
    if not isinstance(grant.expires, int) or isinstance(grant.expires, bool):
        raise ValueError("the expiry is whole seconds since the epoch")


def _check_secret(secret: bytes) -> None:
    if len(secret) < MIN_SECRET_BYTES:
        raise ValueError(f"a token secret has at least {MIN_SECRET_BYTES} bytes")


def _signature(secret: bytes, payload: str) -> bytes:
    return hmac.new(secret, _CONTEXT + payload.encode("ascii"), hashlib.sha256).digest()


def _encode(data: bytes) -> str:
    return base64.urlsafe_b64encode(data).rstrip(b"=").decode("ascii")


def _decode(text: str) -> bytes:
    if not text.isascii() or any(c not in _ALPHABET for c in text):
        raise ValueError("not base64url")
    try:
        data = base64.urlsafe_b64decode(text + "=" * (-len(text) % 4))
    except binascii.Error as error:
        raise ValueError("not base64url") from error
    if _encode(data) != text:  # spare bits set: one token has one spelling only
        raise ValueError("not canonical base64url")
    return data


_ALPHABET = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_")
