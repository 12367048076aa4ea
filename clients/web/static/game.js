// A game against the robot, hosted by dialogd: the board from the committed moves (and the
// move that waits for a verdict), a click (or Enter) to move, a winning move shown by
// clicking the pieces of the line and then the cell the winning piece goes to, and yes/no
// on the robot's claims. The page decides nothing: every view is dialogd's.

import { cellName, drawBoard, landingCell } from "./board.js";
import { button, node, playerName } from "./teach.js";

function boardOf(spec, moves) {
  const cells = Array.from({ length: spec.rows * spec.cols }, () => []);
  for (const m of moves) if (m.cell >= 0) cells[m.cell] = [...cells[m.cell], m.piece];
  return { rows: spec.rows, cols: spec.cols, cells };
}

const RESULTS = { robot: "The robot won", opponent: "You won", draw: "A draw" };

export class GamePanel {
  constructor(root, send) {
    this.root = root;
    this.send = send; // send(command)
    this.view = null;
    this.line = null; // the cells of a winning line being marked, or null
  }

  refused(text) {
    let line = this.root.querySelector(".refusal");
    if (!line) { line = node("p", "refusal"); line.setAttribute("role", "alert"); this.root.appendChild(line); }
    line.textContent = text;
  }

  show(spec, view) {
    if (!this.view || this.view.game_id !== view.game_id || this.view.ply !== view.ply) this.line = null;
    this.view = view;
    this.spec = spec;
    this.draw();
  }

  draw() {
    const { spec, view } = this;
    const moves = view.pending ? [...view.moves, view.pending] : view.moves;
    const board = boardOf(spec, moves);
    const robot = playerName(spec, view.robot_player);
    const you = playerName(spec, spec.players.find((p) => p.id !== view.robot_player)?.id ?? 2);
    const parts = [node("h2", "", `${view.learner} · ${spec.title} · game ${view.index + 1}, depth ${view.depth}`)];
    const sides = node("p", "sides", `You play ${you}; the robot plays ${robot}.`);
    sides.dataset.testid = "game-sides";
    parts.push(sides);
    const status = node("p", "game-status");
    status.dataset.testid = "game-status";
    status.dataset.waiting = view.waiting;
    status.setAttribute("aria-live", "polite");
    const move = (cell, cells = [], won = false) =>
      this.send({ op: "game-move", learner: view.learner, ply: view.ply, cell, won, cells });
    const opts = { labels: true, cell: 44, marks: new Set(this.line ?? view.claim_cells) };
    if (view.waiting === "move" && this.line) {
      opts.onCell = (cell) => {
        if (board.cells[cell].length) {
          if (this.line.has(cell)) this.line.delete(cell); else this.line.add(cell);
          return this.draw();
        }
        const legal = spec.gravity ? landingCell(spec, board, cell % spec.cols) === cell : true;
        if (!legal) return this.refused(`${cellName(spec, cell)} cannot be played now`);
        move(cell, [...this.line, cell].sort((a, b) => a - b), true);
      };
    } else if (view.waiting === "move") {
      if (spec.gravity) opts.onColumn = (col) => { const c = landingCell(spec, board, col); if (c !== null) move(c); };
      else opts.onCell = (cell) => { if (!board.cells[cell].length) move(cell); };
    }
    if (view.waiting === "move") {
      status.textContent = this.line
        ? `Your winning move: click the pieces of your line (${this.line.size} marked), then the empty cell your winning piece goes to.`
        : `Your move (ply ${view.ply + 1}): ${spec.gravity ? "drop a disc into a column" : "click a cell"}.`;
      parts.push(status, drawBoard(spec, board, opts));
      parts.push(this.line
        ? button("Cancel the winning move", "", () => { this.line = null; this.draw(); }, "game-won-cancel")
        : button("This move wins: mark my line", "", () => { this.line = new Set(); this.draw(); }, "game-won"));
    } else if (view.waiting === "verdict") {
      status.textContent = `Robot: ${view.question}`;
      const judge = (verdict) => this.send({ op: "game-judge", learner: view.learner, ply: view.ply, verdict });
      parts.push(status, drawBoard(spec, board, opts), button("Yes", "primary", () => judge(true), "game-yes"),
        button("No", "", () => judge(false), "game-no"));
    } else {
      status.textContent = `Game over. ${RESULTS[view.result] ?? view.result}: ${view.reason}.`;
      parts.push(status, drawBoard(spec, board, opts));
      if (view.lesson) {
        const what = view.lesson.kind === "unseen_loss" ? "a win it did not see" : "a claim you denied";
        parts.push(node("p", "muted", `The robot learned of ${what}: start a session with the policy "play" to teach it.`));
      }
    }
    const refusal = node("p", "refusal");
    refusal.setAttribute("role", "alert");
    parts.push(refusal);
    this.root.hidden = false;
    this.root.replaceChildren(...parts);
  }
}
