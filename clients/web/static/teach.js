// The robot's question and the teacher's answer: the words, the boards they are about, the
// camera image, the two answers as the words mean them, and a demonstration made by
// clicking or by keyboard. The formal question stays on the page for researchers, folded
// away: a person answers the words, never the claim (docs/web.md).

import {
  cellName, describePiece, drawBoard, drawGame, drawPiece, el, emptyBoard, landingCell,
} from "./board.js";

const SHOWN_BOARDS = 4;
const SHOWN_GAMES = 3;
const CLAIMS = {
  all: "claim: every one of these boards is a win",
  none: "claim: none of these boards is a win",
  not_all: "claim: at least one of these boards is not a win",
};

export function node(tag, cls, text) {
  const n = document.createElement(tag);
  if (cls) n.className = cls;
  if (text !== undefined) n.textContent = text;
  return n;
}

export function button(text, cls, onClick, testid) {
  const b = node("button", cls, text);
  b.type = "button";
  if (testid) b.dataset.testid = testid;
  b.addEventListener("click", onClick);
  return b;
}

export function playerName(spec, id) {
  return (spec.players.find((p) => p.id === id) ?? { name: `player ${id}` }).name;
}

function plural(n, word) { return `${n} ${word}${n === 1 ? "" : "s"}`; }

// Where a board shows the way to win the question is about (the rule's pattern, from the
// beliefs): its pieces' shape, moved, turned or mirrored, or for a line any direction,
// matched to the pieces of its owner (any piece where pieces are shared). The best place
// is ringed when it holds all the pattern's pieces or all but one, and a line made longer
// is ringed to its end; none is ringed where the board shows no such place.
export function patternCells(spec, board, pattern) {
  if (!pattern || !pattern.length) return new Set();
  const owner = spec.features.findIndex((f) => f.name === spec.owner_feature);
  const side = owner < 0 ? null : pattern[0][1][owner];
  const like = (r, c) => {
    if (r < 0 || c < 0 || r >= spec.rows || c >= spec.cols) return false;
    const top = (board.cells[r * spec.cols + c] ?? []).at(-1);
    return !!top && (side === null || top[owner] === side);
  };
  const points = pattern.map(([cell]) => [Math.floor(cell / spec.cols), cell % spec.cols]);
  const shapes = [];
  for (const [a, b, c, d] of [[1, 0, 0, 1], [0, 1, -1, 0], [-1, 0, 0, -1], [0, -1, 1, 0],
    [1, 0, 0, -1], [-1, 0, 0, 1], [0, 1, 1, 0], [0, -1, -1, 0]]) {
    shapes.push({ cells: points.map(([r, col]) => [a * r + b * col, c * r + d * col]) });
  }
  const n = points.length;
  const line = n >= 2 && (() => {
    const [dr, dc] = [points[1][0] - points[0][0], points[1][1] - points[0][1]];
    return Math.max(Math.abs(dr), Math.abs(dc)) === 1
      && points.every(([r, c], i) => r === points[0][0] + i * dr && c === points[0][1] + i * dc);
  })();
  if (line) {
    for (const [dr, dc] of [[0, 1], [1, 0], [1, 1], [1, -1]]) {
      shapes.push({ cells: points.map((_, i) => [i * dr, i * dc]), step: [dr, dc] });
    }
  }
  let best = { score: -1, cells: [] };
  for (const shape of shapes) {
    const minR = Math.min(...shape.cells.map(([r]) => r)), minC = Math.min(...shape.cells.map(([, c]) => c));
    for (let r0 = -minR - spec.rows; r0 < spec.rows; r0++) {
      for (let c0 = -minC - spec.cols; c0 < spec.cols; c0++) {
        const placed = shape.cells.map(([r, c]) => [r + r0, c + c0]);
        if (placed.some(([r, c]) => r < 0 || c < 0 || r >= spec.rows || c >= spec.cols)) continue;
        const held = placed.filter(([r, c]) => like(r, c));
        if (held.length > best.score) best = { score: held.length, cells: held, placed, step: shape.step };
      }
    }
  }
  if (best.score < Math.max(2, n - 1)) return new Set();
  const cells = best.cells.map(([r, c]) => [r, c]);
  if (best.step && best.score === n) {
    const [dr, dc] = best.step;
    for (const [from, sign] of [[best.placed.at(-1), 1], [best.placed[0], -1]]) {
      let [r, c] = [from[0] + sign * dr, from[1] + sign * dc];
      while (like(r, c)) { cells.push([r, c]); r += sign * dr; c += sign * dc; }
    }
  }
  return new Set(cells.map(([r, c]) => r * spec.cols + c));
}

export class QuestionPanel {
  constructor(root, send) {
    this.root = root;
    this.send = send; // send(correlationId, answer)
    this.ask = null;
    this.spec = null;
    this.beliefs = [];
    this.boardBoxes = [];
  }

  // The beliefs came (or changed): ring the way to win on the boards shown, if it was not
  // known when they were drawn (the first question after a demonstration comes first).
  know(beliefs) {
    const had = this.rulePattern();
    this.beliefs = beliefs ?? [];
    if (this.ask && !had && this.rulePattern()) this.drawBoardBoxes();
  }

  rulePattern() {
    const rule = this.ask?.question?.act?.rule;
    return this.beliefs.find((b) => b.rule === rule)?.pattern ?? null;
  }

  // The boards in view, drawn (again): the folded ones wait until they are opened, so a
  // question about hundreds of boards (every line of five on a 15x15 board) draws four.
  drawBoardBoxes() {
    const pattern = this.rulePattern();
    const cell = Math.min(36, Math.floor(180 / this.spec.cols));
    for (const [box, board] of this.boardBoxes) {
      const folded = box.closest("details");
      if (folded && !folded.open) { box.replaceChildren(); continue; }
      const highlight = patternCells(this.spec, board, pattern);
      box.replaceChildren(drawBoard(this.spec, board, { cell, highlight }));
      box.dataset.ringed = String(highlight.size);
    }
    if (this.ringNote) this.ringNote.hidden = !pattern;
  }

  clear(text) {
    this.ask = null;
    this.root.classList.remove("busy");
    this.root.replaceChildren(node("p", "waiting", text));
  }

  refused(text) {
    let line = this.root.querySelector(".refusal");
    if (!line) { line = node("p", "refusal"); line.setAttribute("role", "alert"); this.root.appendChild(line); }
    line.textContent = text;
    this.setBusy(false);
  }

  setBusy(busy) {
    for (const b of this.root.querySelectorAll("button")) b.disabled = busy;
    this.root.classList.toggle("busy", busy);
  }

  show(spec, ask) {
    if (this.ask && this.ask.correlation_id === ask.correlation_id) return false;
    this.ask = ask;
    this.spec = spec;
    const act = ask.question.act;
    const card = node("div", "question");
    card.dataset.correlation = ask.correlation_id;
    card.dataset.act = act.type;
    card.appendChild(node("div", "turn", `question ${ask.turn}`));
    const words = node("h2", "nl", ask.nl);
    words.tabIndex = -1;
    words.id = "question-words";
    card.appendChild(words);
    const boards = ask.question.boards;
    const player = playerName(spec, act.player ?? 1);
    this.boardBoxes = [];
    this.ringNote = null;
    if (boards.length) {
      const about = boards.length === 1
        ? `I play ${player}. The board I mean:`
        : `I play ${player}. The ${boards.length} boards these words are about:`;
      card.appendChild(node("p", "about", about));
      const strip = node("div", "boards");
      strip.setAttribute("role", "list");
      const item = (board) => {
        const wrap = node("div", "board-item");
        wrap.setAttribute("role", "listitem");
        this.boardBoxes.push([wrap, board]);
        return wrap;
      };
      for (const board of boards.slice(0, SHOWN_BOARDS)) strip.appendChild(item(board));
      card.appendChild(strip);
      if (boards.length > SHOWN_BOARDS) {
        const rest = node("details", "more-boards");
        rest.appendChild(node("summary", "", `Show the other ${plural(boards.length - SHOWN_BOARDS, "board")}`));
        const more = node("div", "boards");
        more.setAttribute("role", "list");
        for (const board of boards.slice(SHOWN_BOARDS)) more.appendChild(item(board));
        rest.appendChild(more);
        rest.addEventListener("toggle", () => this.drawBoardBoxes());
        card.appendChild(rest);
      }
      this.ringNote = node("p", "count", "Ringed: where each board shows the way to win this question is about.");
      card.appendChild(this.ringNote);
      this.drawBoardBoxes();
    }
    const games = ask.question.sequences ?? [];
    if (games.length) card.appendChild(this.games(spec, games));
    if (ask.image_png_b64) {
      const figure = node("figure", "camera");
      const img = node("img");
      img.src = `data:image/png;base64,${ask.image_png_b64}`;
      img.alt = "the board as the robot's camera sees it";
      figure.appendChild(img);
      figure.appendChild(node("figcaption", "", `the robot's camera (${ask.image_source ?? "image"})`));
      card.appendChild(figure);
    }
    const answers = node("div", "answers");
    card.appendChild(answers);
    const refusal = node("p", "refusal");
    refusal.setAttribute("role", "alert");
    card.appendChild(refusal);
    const formal = node("details", "formal");
    formal.appendChild(node("summary", "", "The question as the robot means it (for researchers)"));
    formal.appendChild(node("code", "formal", ask.formal));
    if (boards.length) formal.appendChild(node("p", "claim", CLAIMS[ask.question.claim] ?? ask.question.claim));
    card.appendChild(formal);
    this.root.replaceChildren(card);
    this.root.classList.remove("busy");
    this.answers(answers, act);
    words.focus({ preventScroll: false });
    return true;
  }

  // A question about order: the games it is about, each from the empty board with its
  // pieces numbered in the order they were played (players alternating from the first).
  games(spec, games) {
    const box = node("div", "order");
    box.appendChild(node("p", "about",
      "Each game is played from the empty board in the order of its numbers, the players taking turns:"));
    const strip = node("div", "games");
    const cell = Math.min(40, Math.floor(240 / spec.cols));
    const figure = (moves, k) => {
      const f = node("figure", "game");
      f.dataset.testid = "game";
      f.appendChild(drawGame(spec, moves, { cell }));
      f.appendChild(node("figcaption", "", `game ${k + 1}: ${moves.length} moves`));
      return f;
    };
    games.slice(0, SHOWN_GAMES).forEach((moves, k) => strip.appendChild(figure(moves, k)));
    box.appendChild(strip);
    box.appendChild(node("p", "count", `${plural(games.length, "game")} in all`));
    if (games.length > SHOWN_GAMES) {
      const rest = node("details", "more-games");
      rest.appendChild(node("summary", "", `Show the other ${plural(games.length - SHOWN_GAMES, "game")}`));
      const more = node("div", "games");
      games.slice(SHOWN_GAMES).forEach((moves, k) => more.appendChild(figure(moves, k + SHOWN_GAMES)));
      rest.appendChild(more);
      box.appendChild(rest);
    }
    return box;
  }

  answers(box, act) {
    const reply = (answer) => () => {
      this.root.querySelector(".refusal").textContent = "";
      this.setBusy(true);
      this.send(this.ask.correlation_id, answer);
    };
    if (act.type === "Start") {
      box.appendChild(button("Begin", "primary", reply({ type: "TeacherStart" }), "begin"));
    } else if (act.type === "Finish") {
      box.appendChild(button("Finish", "primary", reply({ type: "TeacherFinish" }), "finish"));
    } else if (act.type === "RequestNewWinCondition") {
      new DemonstrationEditor(box, this.spec, (demo) => reply(demo)(), () => reply({ type: "Negate" })(),
        (text) => { this.root.querySelector(".refusal").textContent = text; });
    } else {
      // The two answers as the question's words mean them: "No, any order ends in a win"
      // affirms the claim of an order question. dialogd says which answer affirms it.
      const affirmForm = act.win_value !== null && act.win_value !== undefined;
      const acts = (affirms) => (affirmForm ? { type: affirms ? "Affirm" : "Negate" } : { type: "Inform", value: affirms });
      for (const choice of this.ask.answers ?? []) {
        const b = button(choice.says, choice.word === "yes" ? "primary yes" : "no", reply(acts(choice.affirms)), choice.word);
        b.dataset.affirms = String(choice.affirms);
        box.appendChild(b);
      }
    }
  }
}

// Whether the cells touch one another, each to the next, across sides or corners: a
// line with a cell left out (0, 1, 2, 4) does not.
function connected(spec, cells) {
  if (cells.length < 2) return true;
  const left = new Set(cells.slice(1));
  const todo = [cells[0]];
  while (todo.length) {
    const c = todo.pop();
    for (const d of [...left]) {
      const dr = Math.abs(Math.floor(c / spec.cols) - Math.floor(d / spec.cols));
      const dc = Math.abs((c % spec.cols) - (d % spec.cols));
      if (dr <= 1 && dc <= 1) { left.delete(d); todo.push(d); }
    }
  }
  return left.size === 0;
}

// A win set up by clicking (or Enter on a focused column or cell): pick a piece, drop it
// into a column (gravity) or put it on a cell; then mark the pieces that make the win and
// press Done. What was marked is said back, and asked again when it is not what was
// placed: fewer pieces than the winner has on the board, or a gap between them.
class DemonstrationEditor {
  constructor(box, spec, done, none, complain) {
    this.box = box;
    this.spec = spec;
    this.done = done;
    this.complain = complain;
    this.board = emptyBoard(spec);
    this.history = [];
    this.marks = new Set();
    this.mode = "place";
    this.piece = spec.supply[0][0];
    this.player = spec.players[0].id;
    this.instructions = node("p", "instructions");
    this.instructions.id = "demo-instructions";
    this.instructions.setAttribute("aria-live", "polite");
    box.appendChild(this.instructions);
    if (spec.owner_feature && spec.players.length > 1) box.appendChild(this.whose());
    this.palette = node("div", "palette");
    this.palette.setAttribute("role", "group");
    this.palette.setAttribute("aria-label", "pieces to place");
    box.appendChild(this.palette);
    this.editor = node("div", "demo");
    box.appendChild(this.editor);
    this.marked = node("p", "marked-list");
    this.marked.setAttribute("aria-live", "polite");
    box.appendChild(this.marked);
    const tools = node("div", "demo-tools");
    this.modes = {
      place: button("1 · Place pieces", "mode", () => this.setMode("place"), "mode-place"),
      mark: button("2 · Mark the win", "mode", () => this.setMode("mark"), "mode-mark"),
    };
    tools.append(this.modes.place, this.modes.mark,
      button("Undo", "", () => this.undo(), "undo"),
      button("Clear", "", () => this.reset(), "clear"));
    box.appendChild(tools);
    this.confirm = node("div", "confirm");
    this.confirm.setAttribute("role", "alertdialog");
    this.confirm.setAttribute("aria-label", "is this the win you mean?");
    this.confirm.hidden = true;
    box.appendChild(this.confirm);
    const finish = node("div", "demo-finish");
    finish.append(button("Done", "primary", () => this.submit(), "done"),
      button("There is no other way to win", "no", none, "none"));
    box.appendChild(finish);
    this.redraw();
  }

  whose() {
    const set = node("fieldset", "whose");
    set.appendChild(node("legend", "", "Whose win"));
    for (const p of this.spec.players) {
      const label = node("label", "choice");
      const radio = Object.assign(document.createElement("input"), {
        type: "radio", name: "whose-win", value: String(p.id), checked: p.id === this.player,
      });
      radio.dataset.testid = `whose-${p.id}`;
      radio.addEventListener("change", () => { this.player = p.id; this.redraw(); });
      label.append(radio, ` ${p.name}`);
      set.appendChild(label);
    }
    return set;
  }

  winner() { return playerName(this.spec, this.player); }

  owner(code) {
    const i = this.spec.features.findIndex((f) => f.name === this.spec.owner_feature);
    return i < 0 ? null : code[i];
  }

  setMode(mode) { this.mode = mode; this.confirm.hidden = true; this.redraw(); }

  used(code) {
    return this.board.cells.flat().filter((p) => p === code).length;
  }

  redraw() {
    const where = this.spec.gravity ? "drop it into a column" : "click a cell";
    this.instructions.textContent = this.mode === "place"
      ? `Show a win for ${this.winner()}: pick a piece below and ${where}, as many as the win needs; then press “2 · Mark the win”.`
      : `Click each piece that makes the win for ${this.winner()} (again to unmark it), then press Done.`;
    for (const [mode, b] of Object.entries(this.modes)) {
      b.classList.toggle("active", mode === this.mode);
      b.setAttribute("aria-pressed", String(mode === this.mode));
    }
    this.palette.replaceChildren();
    for (const [code, count] of this.spec.supply) {
      const left = count - this.used(code);
      const chip = el("svg", { width: 30, height: 30, class: "chip", "data-piece": code, "aria-hidden": "true" });
      drawPiece(chip, this.spec, code, 15, 15, 13);
      const active = this.piece === code;
      const b = button("", active ? "piece active" : "piece", () => { this.piece = code; this.redraw(); }, `piece-${code}`);
      b.setAttribute("aria-pressed", String(active));
      b.disabled = left <= 0;
      b.append(chip, node("span", "piece-name", describePiece(this.spec, code)), node("span", "left", `${left} left`));
      this.palette.appendChild(b);
    }
    this.palette.classList.toggle("hidden", this.mode !== "place");
    const opts = { cell: 52, labels: true, marks: this.marks };
    if (this.mode === "place" && this.spec.gravity) opts.onColumn = (col) => this.drop(col);
    else opts.onCell = (cell) => (this.mode === "place" ? this.put(cell) : this.toggle(cell));
    const focused = document.activeElement?.getAttribute?.("aria-label");
    const board = drawBoard(this.spec, this.board, opts);
    board.setAttribute("aria-describedby", "demo-instructions");
    this.editor.replaceChildren(board);
    this.editor.dataset.mode = this.mode;
    this.refocus(focused);
    const cells = [...this.marks].sort((a, b) => a - b);
    this.marked.textContent = cells.length
      ? `Marked: ${cells.map((c) => `${describePiece(this.spec, this.board.cells[c].at(-1))} in ${cellName(this.spec, c)}`).join("; ")}.`
      : "";
  }

  // The keyboard stays where it was when the board is drawn again: on the same column or cell.
  refocus(label) {
    if (!label) return;
    const prefix = label.split(":")[0];
    for (const n of this.editor.querySelectorAll("[role=button]")) {
      if (n.getAttribute("aria-label").split(":")[0] === prefix) { n.focus(); return; }
    }
  }

  remember() { this.history.push({ board: structuredClone(this.board), marks: new Set(this.marks) }); }

  drop(col) {
    const cell = landingCell(this.spec, this.board, col);
    if (cell === null) return this.complain(`column ${col + 1} is full`);
    this.put(cell);
  }

  put(cell) {
    if (this.used(this.piece) >= Object.fromEntries(this.spec.supply)[this.piece]) {
      return this.complain(`no ${describePiece(this.spec, this.piece)} left`);
    }
    const stack = this.board.cells[cell];
    if (stack.length && !this.spec.stacking) return this.complain(`${cellName(this.spec, cell)} is taken`);
    this.complain("");
    this.remember();
    this.board.cells[cell] = [...stack, this.piece];
    this.redraw();
  }

  toggle(cell) {
    if (!this.board.cells[cell].length) return this.complain("mark pieces on the board, not empty cells");
    this.complain("");
    this.confirm.hidden = true;
    this.remember();
    if (this.marks.has(cell)) this.marks.delete(cell); else this.marks.add(cell);
    this.redraw();
  }

  undo() {
    const last = this.history.pop();
    if (!last) return;
    this.board = last.board;
    this.marks = last.marks;
    this.confirm.hidden = true;
    this.redraw();
  }

  reset() { this.remember(); this.board = emptyBoard(this.spec); this.marks = new Set(); this.setMode("place"); }

  // What to ask again before sending: the winner's pieces on the board that are not
  // marked, and a gap between the marked ones.
  doubts(pattern) {
    const doubts = [];
    const owns = this.spec.players.find((p) => p.id === this.player)?.owns;
    const theirs = this.board.cells.map((s, i) => [s.at(-1), i])
      .filter(([top]) => top && (!owns || this.owner(top) === owns)).map(([, i]) => i);
    const left = theirs.filter((i) => !this.marks.has(i));
    if (left.length) {
      const whose = owns ? `${this.winner()}'s ` : "";
      doubts.push(`You placed ${plural(theirs.length, `${whose}piece`)} but marked ${pattern.length}: `
        + `the one${left.length === 1 ? "" : "s"} in ${left.map((c) => cellName(this.spec, c)).join(", ")} `
        + `${left.length === 1 ? "is" : "are"} not part of the win.`);
    }
    if (!connected(this.spec, pattern)) doubts.push("The marked pieces do not touch one another: there is a gap between them.");
    return doubts;
  }

  submit() {
    if (!this.board.cells.some((s) => s.length)) return this.complain("place the pieces of a win first");
    if (!this.marks.size) {
      this.setMode("mark");
      return this.complain("now mark the pieces that make the win, then press Done");
    }
    const pattern = [...this.marks].sort((a, b) => a - b);
    const owns = this.spec.players.find((p) => p.id === this.player)?.owns;
    if (owns && pattern.some((c) => this.owner(this.board.cells[c].at(-1)) !== owns)) {
      const others = this.spec.players.filter((p) => p.id !== this.player).map((p) => p.name).join(" or ");
      return this.complain(`the marked pieces are not all ${this.winner()}'s: mark ${this.winner()}'s pieces, or choose ${others} under “Whose win”`);
    }
    const demonstration = { type: "Inform", demonstration: { board: this.board, pattern, player: this.player } };
    const doubts = this.doubts(pattern);
    if (!doubts.length) return this.done(demonstration);
    this.confirm.replaceChildren(
      node("p", "", `${doubts.join(" ")} Is the win for ${this.winner()} just the ${plural(pattern.length, "marked piece")}?`),
      button(`Yes, send these ${pattern.length}`, "primary", () => this.done(demonstration), "confirm-send"),
      button("No, let me change it", "", () => { this.confirm.hidden = true; this.setMode("mark"); }, "confirm-back"));
    this.confirm.hidden = false;
    this.confirm.querySelector("button").focus();
  }
}
