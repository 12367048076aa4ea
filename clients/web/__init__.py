"""The web teacher (`showme web`): a person teaches in the browser, over the same teacher
protocol as every other client of dialogd.

`bridge.py` speaks to dialogd over Zenoh for every tab, `answering.py` checks an answer
before it goes, `knowledge_view.py` folds the learner for the page's figures, `app.py` is
the ASGI app (the page, its files, one WebSocket per tab), `command.py` the command line,
and `static/` the page itself. Playing a game against the robot from the page waits for
the play issue: its moves would come as questions and the teacher's as clicks, as the
demonstration editor in `static/teach.js` already takes them.
"""
