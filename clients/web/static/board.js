// Boards drawn as SVG from the game spec alone (rows, cols, gravity, stacking, features,
// owner feature, players): no game is named here, so a game file works unchanged.
// Row 0 is at the bottom, cell = row * cols + col, as everywhere in showme.

const SVG = "http://www.w3.org/2000/svg";
const COLOUR_WORDS = {
  yellow: "#facc15", red: "#dc2626", blue: "#2563eb", orange: "#f97316", green: "#16a34a",
  black: "#1f2937", white: "#f8fafc", dark: "#57534e", light: "#e7e5e4", purple: "#9333ea",
};
const PALETTE = ["#0891b2", "#c026d3", "#65a30d", "#ea580c", "#4f46e5", "#be123c"];
const SIZE_WORDS = { small: 0.5, medium: 0.72, large: 0.95, tall: 0.95, short: 0.62 };

export function el(name, attrs = {}, parent = null) {
  const node = document.createElementNS(SVG, name);
  for (const [key, value] of Object.entries(attrs)) node.setAttribute(key, String(value));
  if (parent) parent.appendChild(node);
  return node;
}

// Every feature of a piece code as {feature, value, word, index}.
export function pieceWords(spec, code) {
  return spec.features.map((feature, i) => {
    const index = feature.values.indexOf(code[i]);
    return { feature: feature.name, value: code[i], word: feature.words[index] ?? code[i], index };
  });
}

export function describePiece(spec, code) {
  return pieceWords(spec, code).map((w) => w.word).join(" ") + " " + spec.piece_word;
}

// One piece centred on (cx, cy) within radius r: colour from the owner or colour feature,
// size from a size/height word, a square for "square", a hole for "hollow"; a feature the
// drawing does not know is written on the piece, and single-letter marks are drawn as letters.
export function drawPiece(parent, spec, code, cx, cy, r) {
  const g = el("g", { class: "piece", "data-piece": code }, parent);
  el("title", {}, g).textContent = describePiece(spec, code);
  let colour = null, scale = 0.9, square = false, hollow = false, letter = null;
  const labels = [];
  for (const w of pieceWords(spec, code)) {
    const name = w.feature.toLowerCase();
    const word = String(w.word).toLowerCase();
    if (COLOUR_WORDS[word] && (name === spec.owner_feature || name.startsWith("colo"))) {
      colour = COLOUR_WORDS[word];
    } else if (name === spec.owner_feature) {
      colour = PALETTE[Math.max(0, w.index) % PALETTE.length];
      if (String(w.word).length <= 2) letter = String(w.word);
    } else if (SIZE_WORDS[word] !== undefined) {
      scale = SIZE_WORDS[word];
    } else if (word === "square" || word === "round") {
      square = word === "square";
    } else if (word === "hollow" || word === "solid") {
      hollow = word === "hollow";
    } else {
      labels.push(String(w.value));
    }
  }
  colour = colour ?? "#a8a29e";
  const size = r * scale;
  if (letter && !labels.length) {
    const text = el("text", {
      x: cx, y: cy + size * 0.38, "text-anchor": "middle", "font-size": size * 1.25,
      "font-weight": 700, fill: colour, class: "mark",
    }, g);
    text.textContent = letter;
    return g;
  }
  const body = square
    ? el("rect", { x: cx - size, y: cy - size, width: 2 * size, height: 2 * size, rx: size * 0.15 }, g)
    : el("circle", { cx, cy, r: size }, g);
  body.setAttribute("fill", colour);
  body.setAttribute("stroke", "rgba(0,0,0,0.35)");
  body.setAttribute("stroke-width", Math.max(1, r * 0.06));
  if (hollow) el("circle", { cx, cy, r: size * 0.42, fill: "#f8fafc", stroke: "rgba(0,0,0,0.45)" }, g);
  if (labels.length) {
    const text = el("text", {
      x: cx, y: cy + r * 0.18, "text-anchor": "middle", "font-size": r * 0.55, fill: "#111",
    }, g);
    text.textContent = labels.join("");
  }
  return g;
}

// Where a cell is, in a person's words: rows counted from the bottom, columns from the
// left, both from 1 (cell = row * cols + col inside, from 0).
export function cellName(spec, cell) {
  return `row ${Math.floor(cell / spec.cols) + 1} column ${(cell % spec.cols) + 1}`;
}

// What a cell holds, in words: its top piece, and how many it covers in a stack.
export function cellContents(spec, stack) {
  if (!stack || !stack.length) return "empty";
  const top = describePiece(spec, stack[stack.length - 1]);
  return stack.length > 1 ? `${top} on top of ${stack.length - 1} more` : top;
}

// The board for a screen reader: every piece and its cell, the marked ones and the move
// numbers said as such ("yellow disc in row 1 column 1, move 3, marked").
export function describeBoard(spec, board, opts = {}) {
  const marks = opts.marks ?? new Set();
  const parts = [];
  board.cells.forEach((stack, i) => {
    if (!stack || !stack.length) return;
    let text = `${cellContents(spec, stack)} in ${cellName(spec, i)}`;
    if (opts.numbers?.has(i)) text += `, move ${opts.numbers.get(i)}`;
    if (marks.has(i)) text += ", marked";
    if (opts.highlight?.has(i)) text += ", ringed";
    parts.push(text);
  });
  const count = parts.length ? `${parts.length} piece${parts.length === 1 ? "" : "s"}: ${parts.join("; ")}` : "empty";
  return `${spec.title} board, ${count}.`;
}

function pressable(node, label, act) {
  node.setAttribute("role", "button");
  node.setAttribute("tabindex", "0");
  node.setAttribute("aria-label", label);
  node.addEventListener("click", act);
  node.addEventListener("keydown", (event) => {
    if (event.key === "Enter" || event.key === " ") { event.preventDefault(); act(); }
  });
}

// The whole board. opts: cell (px), marks (Set of cells ringed as the win), highlight
// (Set), numbers (Map cell -> move number, written on the piece), onCell(cell),
// onColumn(col), labels (row/column numbers). A board one clicks is a group of buttons
// (a cell, or a column under gravity) that the keyboard reaches too; any other is an
// image whose name says every piece and its cell.
export function drawBoard(spec, board, opts = {}) {
  const cell = opts.cell ?? 40;
  const pad = opts.labels ? 22 : 6;
  const width = spec.cols * cell + pad + 6;
  const height = spec.rows * cell + pad + 6;
  const interactive = !!(opts.onCell || (opts.onColumn && spec.gravity));
  const description = describeBoard(spec, board, opts);
  const svg = el("svg", {
    width, height, viewBox: `0 0 ${width} ${height}`,
    class: `board ${spec.gravity ? "gravity" : "flat"}`, role: interactive ? "group" : "img",
    "aria-label": description,
  });
  if (!interactive) el("title", {}, svg).textContent = description;
  const x0 = opts.labels ? pad : 3, y0 = 3;
  el("rect", {
    x: x0, y: y0, width: spec.cols * cell, height: spec.rows * cell,
    rx: cell * 0.12, class: "frame",
  }, svg);
  const marks = opts.marks ?? new Set();
  const highlight = opts.highlight ?? new Set();
  const numberSize = Math.max(12, cell * 0.5);
  for (let i = 0; i < spec.rows * spec.cols; i++) {
    const row = Math.floor(i / spec.cols), col = i % spec.cols;
    const cx = x0 + col * cell + cell / 2;
    const cy = y0 + (spec.rows - 1 - row) * cell + cell / 2;
    const g = el("g", { class: "cell", "data-cell": i, "data-row": row, "data-col": col }, svg);
    if (spec.gravity) el("circle", { cx, cy, r: cell * 0.42, class: "hole" }, g);
    else el("rect", {
      x: cx - cell / 2 + 1, y: cy - cell / 2 + 1, width: cell - 2, height: cell - 2, class: "square",
    }, g);
    const stack = board.cells[i] ?? [];
    if (stack.length) {
      const piece = drawPiece(g, spec, stack[stack.length - 1], cx, cy, cell * 0.42);
      if (!interactive) piece.setAttribute("aria-hidden", "true");
    }
    if (stack.length > 1) {
      el("text", { x: cx + cell * 0.3, y: cy - cell * 0.25, class: "stack", "font-size": cell * 0.26 }, g)
        .textContent = `${stack.length}`;
    }
    if (opts.numbers?.has(i)) {
      el("text", {
        x: cx, y: cy + numberSize * 0.36, class: "move-number", "font-size": numberSize,
        "text-anchor": "middle", "data-cell": i, "data-move": opts.numbers.get(i),
      }, g).textContent = `${opts.numbers.get(i)}`;
    }
    if (highlight.has(i)) el("circle", { cx, cy, r: cell * 0.46, class: "highlight" }, g);
    if (marks.has(i)) el("circle", { cx, cy, r: cell * 0.47, class: "marked" }, g);
    if (opts.onCell) {
      const state = marks.has(i) ? ", marked" : "";
      pressable(g, `${cellName(spec, i)}: ${cellContents(spec, stack)}${state}`, () => opts.onCell(i));
      if (marks.has(i)) g.setAttribute("aria-pressed", "true");
    }
  }
  if (opts.onColumn && spec.gravity && !opts.onCell) {
    for (let col = 0; col < spec.cols; col++) {
      const hit = el("rect", {
        x: x0 + col * cell, y: y0, width: cell, height: spec.rows * cell,
        class: "column", "data-column": col,
      }, svg);
      pressable(hit, `drop into column ${col + 1}`, () => opts.onColumn(col));
    }
  }
  if (opts.labels) {
    for (let col = 0; col < spec.cols; col++) {
      el("text", { x: x0 + col * cell + cell / 2, y: height - 4, class: "label", "aria-hidden": "true" }, svg)
        .textContent = col + 1;
    }
    for (let row = 0; row < spec.rows; row++) {
      el("text", {
        x: pad / 2, y: y0 + (spec.rows - 1 - row) * cell + cell / 2 + 4, class: "label", "aria-hidden": "true",
      }, svg).textContent = row + 1;
    }
  }
  return svg;
}

// The piece in a gravity column's lowest empty cell, or null when the column is full.
export function landingCell(spec, board, col) {
  for (let row = 0; row < spec.rows; row++) {
    const i = row * spec.cols + col;
    if (!(board.cells[i] ?? []).length) return i;
  }
  return null;
}

export function emptyBoard(spec) {
  return { rows: spec.rows, cols: spec.cols, cells: Array.from({ length: spec.rows * spec.cols }, () => []) };
}

// A game played from the empty board, [cell, piece code] per move, players alternating:
// its last position, every piece numbered by the move that placed it.
export function drawGame(spec, moves, opts = {}) {
  const board = emptyBoard(spec);
  const numbers = new Map();
  moves.forEach(([cell, code], i) => {
    board.cells[cell] = [...board.cells[cell], code];
    numbers.set(cell, i + 1);
  });
  return drawBoard(spec, board, { ...opts, numbers });
}
