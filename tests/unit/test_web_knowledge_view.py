"""The page's view of a learner folds dialogd's published events once each and in order:
a copy of an event already read is skipped, a missed one is noticed (the bridge then reads
the stream again). Judged against `replay`, the learner's own fold."""

from showme.clients.evaluation.sessions import run_session
from showme.clients.web.knowledge_view import LearnerView
from showme.service.knowledge.learner import replay


def test_events_as_published_fold_to_the_learner_and_show_its_figures() -> None:
    events = run_session("connect4", "best", 2).events
    view = LearnerView(events[:3])
    for version, event in enumerate(events, start=1):
        assert view.add(version, event)  # the first three again: already folded, skipped
    assert view.state == replay(events)
    payload = view.payload()
    assert [rule["rule"] for rule in payload["beliefs"]] == [1]
    assert payload["recognised"] == 69  # Connect Four's lines of four, all known at the end
    assert payload["tree_svg"].startswith("<svg") and payload["branches"] == 4


def test_a_missed_event_is_noticed_not_folded() -> None:
    events = run_session("tictactoe", "best", 1).events
    view = LearnerView(events[:2])
    assert not view.add(4, events[3])
    assert view.version == 2
