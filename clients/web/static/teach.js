// The robot's question and the teacher's answer: words and formal form, the boards it is
// about, the camera image, yes/no buttons, and a demonstration made by clicking.

import { describePiece, drawBoard, drawGame, drawPiece, el, emptyBoard, landingCell } from "./board.js";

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

export class QuestionPanel {
  constructor(root, send) {
    this.root = root;
    this.send = send; // send(correlationId, answer)
    this.ask = null;
    this.spec = null;
  }

  clear(text) {
    this.ask = null;
    this.root.replaceChildren(node("p", "waiting", text));
  }

  refused(text) {
    const line = this.root.querySelector(".refusal");
    if (line) line.textContent = text;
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
    card.appendChild(node("div", "turn", `turn ${ask.turn}`));
    card.appendChild(node("p", "nl", ask.nl));
    card.appendChild(node("code", "formal", ask.formal));
    const boards = ask.question.boards;
    const cell = Math.min(36, Math.floor(156 / spec.cols));
    if (boards.length) {
      card.appendChild(node("p", "claim", CLAIMS[ask.question.claim] ?? ask.question.claim));
      const strip = node("div", "boards");
      for (const board of boards.slice(0, SHOWN_BOARDS)) strip.appendChild(drawBoard(spec, board, { cell }));
      card.appendChild(strip);
      const more = boards.length > SHOWN_BOARDS ? `, ${SHOWN_BOARDS} shown` : "";
      card.appendChild(node("p", "count", `${boards.length} board${boards.length === 1 ? "" : "s"} in all${more}`));
    }
    const games = ask.question.sequences ?? [];
    if (games.length) card.appendChild(this.games(spec, games, cell));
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
    card.appendChild(node("p", "refusal"));
    this.root.replaceChildren(card);
    this.answers(answers, act);
    return true;
  }

  // A question about order: the games it is about, each from the empty board with its
  // pieces numbered in the order they were played (players alternating from the first).
  games(spec, games, cell) {
    const box = node("div", "order");
    box.appendChild(node("p", "claim",
      "and each of these games, played in the order of its numbers, reaches the win at its last move and no win before"));
    const strip = node("div", "games");
    games.slice(0, SHOWN_GAMES).forEach((moves, k) => {
      const figure = node("figure", "game");
      figure.dataset.testid = "game";
      figure.appendChild(drawGame(spec, moves, { cell }));
      figure.appendChild(node("figcaption", "", `game ${k + 1}: ${moves.length} moves`));
      strip.appendChild(figure);
    });
    box.appendChild(strip);
    const more = games.length > SHOWN_GAMES ? `, ${SHOWN_GAMES} shown` : "";
    box.appendChild(node("p", "count", `${games.length} game${games.length === 1 ? "" : "s"} in all${more}`));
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
        box.appendChild(button(choice.says, choice.word === "yes" ? "primary yes" : "no", reply(acts(choice.affirms)), choice.word));
      }
    }
  }
}

// A win set up by clicking: pick a piece, click a column (gravity) or a cell to place it;
// then mark the pieces that make the win and press Done. Undo takes the last step back.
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
    this.editor = node("div", "demo");
    box.appendChild(this.editor);
    const tools = node("div", "demo-tools");
    this.modes = {
      place: button("1 · place pieces", "mode", () => this.setMode("place"), "mode-place"),
      mark: button("2 · mark the win", "mode", () => this.setMode("mark"), "mode-mark"),
    };
    tools.append(this.modes.place, this.modes.mark,
      button("Undo", "", () => this.undo(), "undo"),
      button("Clear", "", () => this.reset(), "clear"));
    box.appendChild(tools);
    const finish = node("div", "demo-finish");
    finish.append(button("Done", "primary", () => this.submit(), "done"),
      button("There is no other way to win", "no", none, "none"));
    box.appendChild(finish);
    this.palette = node("div", "palette");
    box.insertBefore(this.palette, this.editor);
    this.redraw();
  }

  setMode(mode) { this.mode = mode; this.redraw(); }

  used(code) {
    return this.board.cells.flat().filter((p) => p === code).length;
  }

  redraw() {
    for (const [mode, b] of Object.entries(this.modes)) b.classList.toggle("active", mode === this.mode);
    this.palette.replaceChildren();
    for (const [code, count] of this.spec.supply) {
      const left = count - this.used(code);
      const chip = el("svg", { width: 34, height: 34, class: "chip", "data-piece": code });
      drawPiece(chip, this.spec, code, 17, 17, 15);
      const b = button("", this.piece === code ? "piece active" : "piece", () => { this.piece = code; this.redraw(); }, `piece-${code}`);
      b.title = `${describePiece(this.spec, code)} (${left} left)`;
      b.disabled = left <= 0;
      b.append(chip, node("span", "left", `${left}`));
      this.palette.appendChild(b);
    }
    this.palette.classList.toggle("hidden", this.mode !== "place");
    const opts = { cell: 52, labels: true, marks: this.marks };
    if (this.mode === "place" && this.spec.gravity) opts.onColumn = (col) => this.drop(col);
    else opts.onCell = (cell) => (this.mode === "place" ? this.put(cell) : this.toggle(cell));
    this.editor.replaceChildren(drawBoard(this.spec, this.board, opts));
    this.editor.dataset.mode = this.mode;
  }

  remember() { this.history.push({ board: structuredClone(this.board), marks: new Set(this.marks) }); }

  drop(col) {
    const cell = landingCell(this.spec, this.board, col);
    if (cell === null) return this.complain(`column ${col} is full`);
    this.put(cell);
  }

  put(cell) {
    if (this.used(this.piece) >= Object.fromEntries(this.spec.supply)[this.piece]) {
      return this.complain(`no ${describePiece(this.spec, this.piece)} left`);
    }
    const stack = this.board.cells[cell];
    if (stack.length && !this.spec.stacking) return this.complain(`cell ${cell} is taken`);
    this.complain("");
    this.remember();
    this.board.cells[cell] = [...stack, this.piece];
    this.redraw();
  }

  toggle(cell) {
    if (!this.board.cells[cell].length) return this.complain("mark pieces on the board, not empty cells");
    this.complain("");
    this.remember();
    if (this.marks.has(cell)) this.marks.delete(cell); else this.marks.add(cell);
    this.redraw();
  }

  undo() {
    const last = this.history.pop();
    if (!last) return;
    this.board = last.board;
    this.marks = last.marks;
    this.redraw();
  }

  reset() { this.remember(); this.board = emptyBoard(this.spec); this.marks = new Set(); this.setMode("place"); }

  submit() {
    if (!this.board.cells.some((s) => s.length)) return this.complain("place the pieces of a win first");
    if (!this.marks.size) {
      this.setMode("mark");
      return this.complain("now mark the pieces that make the win, then press Done");
    }
    const pattern = [...this.marks].sort((a, b) => a - b);
    this.done({ type: "Inform", demonstration: { board: this.board, pattern, player: 1 } });
  }
}
