// The web teacher: one WebSocket to the showme web server, which speaks to dialogd.
// The session shown is in the address (#session=ID), so a reload comes back to it and
// dialogd's pending question; everything shown comes from messages, never from guesses.

import { drawBeliefs, drawTree } from "./knowledge.js";
import { GamePanel } from "./game.js";
import { QuestionPanel } from "./teach.js";

const $ = (id) => document.getElementById(id);
const state = { socket: null, session: null, spec: null, info: null, presence: {}, clickAt: null, clickAct: null };
// Click-to-next-question times (ms), read by the benchmark and the browser tests.
// `samples` also says what the answer was: after a demonstration the robot sets the board up
// and reads it with its camera before the next question can come.
window.showme = { timings: [], samples: [], questions: 0, shown: null, ask: null };

const panel = new QuestionPanel($("question"), (correlationId, answer) => {
  state.clickAt = performance.now();
  state.clickAct = answer.demonstration ? "demonstration" : answer.type;
  send({ op: "answer", session: state.session, correlation_id: correlationId, answer });
});

const game = new GamePanel($("play-game"), (command) => send(command));

function send(command) {
  if (state.socket && state.socket.readyState === WebSocket.OPEN) state.socket.send(JSON.stringify(command));
  else panel.refused("not connected to the web server: waiting for it");
}

function sessionFromAddress() {
  const match = location.hash.match(/session=([^&]+)/);
  return match ? decodeURIComponent(match[1]) : null;
}

// A study's link carries its token (?token=...): the socket presents it, and the page
// shows the participant's instructions and Begin instead of the forms.
const token = new URLSearchParams(location.search).get("token");

function connect() {
  const query = token ? `?token=${encodeURIComponent(token)}` : "";
  const socket = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws${query}`);
  state.socket = socket;
  socket.onopen = () => {
    banner("web", null);
    send({ op: "list" });
    const session = sessionFromAddress();
    if (session) send({ op: "watch", session });
  };
  socket.onmessage = (event) => receive({ ...JSON.parse(event.data), receivedAt: performance.now() });
  socket.onclose = () => {
    banner("web", "The web server went away: reconnecting…");
    setTimeout(connect, 1000);
  };
}

function banner(key, text) {
  const box = $("banners");
  let line = box.querySelector(`[data-key="${key}"]`);
  if (!text) { if (line) line.remove(); return; }
  if (!line) { line = document.createElement("div"); line.dataset.key = key; line.className = "banner"; box.appendChild(line); }
  line.textContent = text;
}

const handlers = {
  hello(m) {
    if (m.study) showStudy(m.study);
    $("game").replaceChildren(...m.games.map((g) => new Option(g.title, g.name)));
    $("play-game-name").replaceChildren(...m.games.map((g) => new Option(g.title, g.name)));
    $("policy").replaceChildren(...m.policies.map((p) => new Option(p, p, p === "best", p === "best")));
  },
  presence(m) {
    state.presence = m;
    for (const process of ["dialogd", "robotd"]) {
      const pill = $(`alive-${process}`);
      pill.classList.toggle("up", !!m[process]);
      pill.title = m[process] ? `${process} is here` : `${process} is away`;
    }
    banner("dialogd", m.dialogd ? null
      : "dialogd is not running (start it with `showme dialogd` or use `showme teach`): the page waits for it.");
    for (const id of ["start", "play", "study-begin"]) {
      $(id).disabled = !m.dialogd;
      $(id).title = m.dialogd ? "" : "dialogd is not running";
    }
    banner("robotd", m.robotd ? null : "robotd is away: sessions on the robot's board wait for it.");
    $("question").classList.toggle("offline", !m.dialogd);
  },
  sessions(m) { drawSessions(m.sessions); if (m.study) drawStudy(m.study); },
  "study-done"() { send({ op: "list" }); },
  started(m) { setSession(m.session); send({ op: "list" }); },
  watching(m) { setSession(m.session); },
  paused() { send({ op: "list" }); },
  session(m) {
    state.info = m.info;
    state.spec = m.spec;
    if (m.info.session_id !== state.session) setSession(m.info.session_id);
    drawHeader();
    if (m.info.status !== "running") panel.clear(statusText(m.info.status, m.info.reason));
  },
  question(m) {
    if (m.ask.session_id !== state.session || !state.spec) return;
    state.info = { ...state.info, status: "running", turn: m.ask.turn };
    drawHeader();
    if (!panel.show(state.spec, m.ask)) return;
    window.showme.questions += 1;
    window.showme.shown = m.ask.correlation_id;
    window.showme.ask = m.ask;
    const clickAt = state.clickAt, after = state.clickAct;
    const received = clickAt === null ? null : m.receivedAt - clickAt;
    state.clickAt = null;
    requestAnimationFrame(() => {
      if (clickAt !== null) {
        const ms = performance.now() - clickAt;
        window.showme.timings.push(ms);
        window.showme.samples.push({ ms, after, received });
      }
      document.body.dataset.correlation = m.ask.correlation_id;
    });
  },
  status(m) {
    if (m.session_id !== state.session) return;
    state.info = { ...state.info, status: m.status, reason: m.reason };
    drawHeader();
    if (m.status !== "running") { state.clickAt = null; panel.clear(statusText(m.status, m.reason)); }
    send({ op: "list" });
  },
  knowledge(m) {
    drawBeliefs($("beliefs"), m.beliefs, state.spec);
    panel.know(m.beliefs);
    drawTree($("tree"), m.tree_svg);
    $("known").textContent = m.beliefs.length
      ? `${m.beliefs.length} rule(s); recognises ${m.recognised} winning pattern(s); ${m.branches} branch(es) in the tree`
      : "";
  },
  accepted(m) {
    if (m.duplicate) { state.clickAt = null; panel.refused("That question was already answered (in another tab?)."); }
  },
  game(m) {
    $("play-error").textContent = "";
    showTeaching(!!state.session);  // a game with no session open: the game comes first
    game.show(m.spec, m.view);
    send({ op: "list" });
  },
  refused(m) {
    if (String(m.op).startsWith("game") || m.op === "play") {
      if ($("play-game").hidden || m.op === "play") $("play-error").textContent = m.message;
      else game.refused(m.message);
      return;
    }
    state.clickAt = null;
    if (state.study && (m.op === "begin" || !state.session)) $("study-error").textContent = m.message;
    else if (m.op === "start" || m.op === "list" || !state.session) $("form-error").textContent = m.message;
    else panel.refused(m.message);
  },
};

function receive(message) {
  const handle = handlers[message.kind];
  if (handle) handle(message);
  document.body.dataset.lastMessage = message.kind;
}

function statusText(status, reason) {
  if (status === "finished") return `The session is finished${reason ? `: ${reason}` : ""}.`;
  if (status === "paused") {
    const then = state.presence.robotd === false
      ? "It goes on by itself when robotd is back."
      : "Resume it to go on.";
    return `The session is paused${reason ? ` (${reason})` : ""}. ${then}`;
  }
  return "Waiting for the robot's next question…";
}

function showStudy(study) {
  state.study = study;
  $("study-card").hidden = false;
  $("start-card").hidden = true;
  $("play-card").hidden = true;
  document.querySelector(".games-title").hidden = true;
  $("games").closest("table").hidden = true;
  $("no-games").hidden = true;
  $("study-title").textContent = study.title || "Teach the robot";
  $("study-who").textContent = `You are participant ${study.participant}.`;
  $("study-instructions").textContent = study.instructions;
  $("session-title").textContent = "Read the instructions, then press Begin";
}

function drawStudy(progress) {
  $("study-games").replaceChildren(...progress.games.map((g, n) => {
    const item = document.createElement("li");
    item.textContent = `Game ${n + 1}: ${g.game}, ${g.status}`;
    item.dataset.status = g.status;
    return item;
  }));
  // A game left unfinished (a tab closed, a pause) is gone on with; the button hides only
  // while this tab shows that session running.
  const current = progress.games.find((g) => g.status === "running" || g.status === "paused");
  const shown = current && current.session === state.session && state.info && state.info.status === "running";
  $("study-done").hidden = !progress.done;
  $("study-begin").hidden = progress.done || !!shown;
  $("study-begin").textContent = current ? "Go on"
    : progress.games.some((g) => g.status === "finished") ? "Next game" : "Begin";
}

function showTeaching(shown) {
  $("question").hidden = !shown;
  document.querySelector(".session-head").hidden = !shown;
}

function setSession(sessionId) {
  showTeaching(true);
  if (state.session !== sessionId) {
    state.session = sessionId;
    state.clickAt = null;
    Object.assign(window.showme, { shown: null, ask: null });
    delete document.body.dataset.correlation;
    $("session-status").dataset.status = "";
    panel.clear("Waiting for the robot's question…");
  }
  if (sessionFromAddress() !== sessionId) history.replaceState(null, "", `#session=${encodeURIComponent(sessionId)}`);
  for (const row of document.querySelectorAll("#sessions tr")) row.classList.toggle("current", row.dataset.session === sessionId);
}

function drawHeader() {
  const info = state.info;
  if (!info) return;
  $("session-title").textContent = `${info.learner} · ${state.spec ? state.spec.title : info.game} · ${info.policy || ""}`;
  $("session-status").textContent = `${info.status}, turn ${info.turn}`;
  $("session-status").dataset.status = info.status;
  $("pause").hidden = info.status !== "running";
  $("resume").hidden = info.status !== "paused";
}

// A game against the robot is kept as a session of its own (`<learner>.game-<n>`): it is
// listed under Games, never as a teaching session, and opened as a game.
const GAME_ID = /\.game-\d+$/;

function drawSessions(sessions) {
  const teaching = sessions.filter((s) => !GAME_ID.test(s.session_id));
  const games = sessions.filter((s) => GAME_ID.test(s.session_id));
  drawRows($("sessions"), teaching, (s) => send({ op: "watch", session: s.session_id }));
  drawRows($("games"), games, (s) => send({ op: "game", learner: s.learner }));
  $("no-sessions").hidden = teaching.length > 0;
  $("no-games").hidden = games.length > 0;
}

function drawRows(body, sessions, open) {
  body.replaceChildren();
  for (const s of [...sessions].reverse()) {
    const row = document.createElement("tr");
    row.dataset.session = s.session_id;
    row.dataset.status = s.status;
    row.classList.toggle("current", s.session_id === state.session);
    const who = document.createElement("td");
    const link = Object.assign(document.createElement("button"), { type: "button", className: "link", textContent: s.learner });
    link.setAttribute("aria-label", `open ${s.session_id}: ${s.learner}, ${s.game}, ${s.status}`);
    link.addEventListener("click", () => open(s));
    who.append(link, Object.assign(document.createElement("small"), { textContent: s.session_id }));
    row.appendChild(who);
    for (const text of [s.game, s.status]) {
      const cell = document.createElement("td");
      cell.textContent = text;
      row.appendChild(cell);
    }
    row.addEventListener("click", (event) => { if (event.target === row || event.target.tagName === "TD") open(s); });
    body.appendChild(row);
  }
}

$("start-form").addEventListener("submit", (event) => {
  event.preventDefault();
  $("form-error").textContent = "";
  send({
    op: "start", learner: $("learner").value, game: $("game").value,
    policy: $("policy").value, seed: Number($("seed").value || 0),
  });
});
$("play-form").addEventListener("submit", (event) => {
  event.preventDefault();
  $("play-error").textContent = "";
  send({
    op: "play", learner: $("play-learner").value, game: $("play-game-name").value,
    depth: Number($("play-depth").value || 4),
  });
});
$("study-begin").addEventListener("click", () => { $("study-error").textContent = ""; send({ op: "begin" }); });
$("pause").addEventListener("click", () => send({ op: "pause", session: state.session }));
$("resume").addEventListener("click", () => send({ op: "resume", session: state.session }));
$("refresh").addEventListener("click", () => send({ op: "list" }));
window.addEventListener("hashchange", () => {
  const session = sessionFromAddress();
  if (session && session !== state.session) send({ op: "watch", session });
});
connect();
