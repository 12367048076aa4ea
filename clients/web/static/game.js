// A game against the robot, hosted by dialogd: the board from the committed moves (and the
// move that waits for a verdict), a click to move, "this move wins" with the cells of the
// line, and yes/no on the robot's claims. The page decides nothing: every view is dialogd's.

import { drawBoard, landingCell } from "./board.js";
import { button, node } from "./teach.js";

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
  }

  refused(text) {
    let line = this.root.querySelector(".refusal");
    if (!line) { line = node("p", "refusal"); this.root.appendChild(line); }
    line.textContent = text;
  }

  show(spec, view) {
    this.view = view;
    const moves = view.pending ? [...view.moves, view.pending] : view.moves;
    const board = boardOf(spec, moves);
    const title = node("h2", "", `${view.learner} · ${spec.title} · game ${view.index + 1}, depth ${view.depth}`);
    const parts = [title];
    const wins = node("label", "wins");
    const won = Object.assign(document.createElement("input"), { type: "checkbox" });
    won.dataset.testid = "game-won";
    const cells = Object.assign(document.createElement("input"), { placeholder: "cells of your line, e.g. 0 7 14 21" });
    cells.dataset.testid = "game-cells";
    wins.append(won, " this move wins: ", cells);
    const move = (cell) => {
      if (cell === null || view.waiting !== "move") return;
      const line = cells.value.split(/[\s,]+/).filter(Boolean).map(Number);
      this.send({ op: "game-move", learner: view.learner, ply: view.ply, cell, won: won.checked, cells: line });
    };
    const opts = { labels: true, cell: 44, marks: new Set(view.claim_cells) };
    if (view.waiting === "move") {
      if (spec.gravity) opts.onColumn = (col) => move(landingCell(spec, board, col));
      else opts.onCell = (cell) => move(board.cells[cell].length ? null : cell);
    }
    parts.push(drawBoard(spec, board, opts));
    const status = node("p", "game-status");
    status.dataset.testid = "game-status";
    status.dataset.waiting = view.waiting;
    if (view.waiting === "move") {
      status.textContent = `Your move (ply ${view.ply + 1}): click a ${spec.gravity ? "column" : "cell"}.`;
      parts.push(status, wins);
    } else if (view.waiting === "verdict") {
      status.textContent = `Robot: ${view.question}`;
      const judge = (verdict) => this.send({ op: "game-judge", learner: view.learner, ply: view.ply, verdict });
      parts.push(status, button("Yes", "primary", () => judge(true), "game-yes"),
        button("No", "", () => judge(false), "game-no"));
    } else {
      status.textContent = `${RESULTS[view.result] ?? view.result}: ${view.reason}.`;
      parts.push(status);
      if (view.lesson) {
        const what = view.lesson.kind === "unseen_loss" ? "a win it did not see" : "a claim you denied";
        parts.push(node("p", "muted", `The robot learned of ${what}: start a session with the policy "play" to teach it.`));
      }
    }
    this.root.hidden = false;
    this.root.replaceChildren(...parts);
  }
}
