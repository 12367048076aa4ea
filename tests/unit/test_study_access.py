"""What a served study's token opens (`clients/study/access.py`): a participant's, the
learners of their own plan and no other; the experimenter's, none; a token past its
expiry, for the other role, or for a participant not in the study, nothing."""

from __future__ import annotations

from pathlib import Path

import pytest

from showme.clients.study.access import Access
from showme.clients.study.study_file import parse_study
from showme.clients.web.tokens import Grant, TokenRefused, sign_token

STUDY = """
name = "pilot"
participants = 3
games = ["connect4", "tictactoe"]
[assignment]
method = "counterbalanced"
[[conditions]]
name = "best"
policy = "best"
instructions = "Teach it."
"""
SECRET = b"s" * 32
NOW = 1_800_000_000


def _access() -> Access:
    return Access(parse_study(STUDY, Path("study.toml")), SECRET, clock=lambda: NOW)


def test_a_participant_opens_their_own_learners_only() -> None:
    access = _access()
    grant = access.grant(access.link_token("p02", NOW + 60), "participant")
    assert access.learners(grant) == ("pilot-p02-1", "pilot-p02-2")
    assert access.may_open(grant, "pilot-p02-2")
    for other in ("pilot-p01-1", "pilot-p03-2", "pilot-p02-3", "ada"):
        assert not access.may_open(grant, other), other


def test_the_experimenter_opens_no_learner_and_no_session_socket() -> None:
    access = _access()
    token = access.link_token(None, NOW + 60)
    assert access.learners(access.grant(token, "experimenter")) == ()
    with pytest.raises(TokenRefused, match="for the participant, not for the experimenter"):
        access.grant(token, "participant")


@pytest.mark.parametrize(
    ("token", "reason"),
    [
        (None, "malformed"),
        ("", "malformed"),
        (sign_token(SECRET, Grant("pilot", "participant", "p01", NOW)), "expired"),
        (sign_token(b"t" * 32, Grant("pilot", "participant", "p01", NOW + 60)), "forged"),
        (sign_token(SECRET, Grant("other", "participant", "p01", NOW + 60)), "other_study"),
        (sign_token(SECRET, Grant("pilot", "participant", "p04", NOW + 60)), "malformed"),
    ],
)
def test_what_opens_nothing(token: str | None, reason: str) -> None:
    with pytest.raises(TokenRefused) as refused:
        _access().grant(token, "participant")
    assert refused.value.reason == reason


def test_links_name_the_first_allowed_origin_else_the_address_served() -> None:
    from argparse import Namespace

    from showme.clients.study.serve import link_base

    served = "http://127.0.0.1:8080"
    assert link_base(Namespace(allow_origin=None), served) == served
    proxied = Namespace(allow_origin=["https://Lab.Example.org:443/", "https://other.org"])
    assert link_base(proxied, served) == "https://lab.example.org"
