// What the robot knows, redrawn as each event commits: the belief vectors of eq. (1) as
// bars (the paper's Figure 3) and the learned extensive-form tree (Figure 4).

import { cellName, describePiece } from "./board.js";

// Each component of eq. (1) and each of its positions, said as what believing it means:
// "quantity 1.00" reads as "it wins by quantity"; it means that every piece is needed.
const COMPONENT_NAMES = {
  property: "What the win needs", permute: "Order of the moves", translate: "Where on the board",
  rotate: "Turned", other_player: "The other player's pieces", coordinate: "The cells of the pattern",
};
const POSITION_WORDS = {
  property: { quantity: "every piece is needed", pattern: "the shape matters", longer: "a longer line wins too",
    shared: "another shared feature wins too", as_before: "features count as in the first rule" },
  permute: { any_order: "any order wins" },
  translate: { All: "anywhere it fits" },
  rotate: { All: "turned any way that fits" },
  other_player: { no_effect: "their pieces elsewhere do not spoil it" },
};

function positionWords(spec, component, position) {
  if (position === "None") return "none of these";
  const known = POSITION_WORDS[component]?.[position];
  if (known) return known;
  if (component === "coordinate" && spec && /^\d+$/.test(position)) return cellName(spec, Number(position));
  if (component === "rotate" && /^-?\d+$/.test(position)) return `turned by ${position}°`;
  if (component === "translate") return `shifted by ${position}`;
  if (component === "property") return `the ${position} matters`;
  return position;
}

function node(tag, cls, text) {
  const n = document.createElement(tag);
  if (cls) n.className = cls;
  if (text !== undefined) n.textContent = text;
  return n;
}

function bar(spec, component, position, value) {
  const row = node("div", "bar-row");
  const words = positionWords(spec, component, position);
  row.appendChild(node("span", "bar-label", words));
  row.title = `${component}: ${position}`;
  row.setAttribute("aria-label", `${words}: ${value.toFixed(2)}`);
  const track = node("span", "bar-track");
  const fill = node("span", position === "None" ? "bar-fill none" : "bar-fill");
  fill.style.width = `${Math.round(value * 100)}%`;
  track.appendChild(fill);
  row.appendChild(track);
  row.appendChild(node("span", "bar-value", value.toFixed(2)));
  row.dataset.position = position;
  row.dataset.value = String(value);
  return row;
}

export function drawBeliefs(container, beliefs, spec = null) {
  container.replaceChildren();
  if (!beliefs.length) {
    container.appendChild(node("p", "muted", "No rule yet: every vector has its mass on None."));
    return;
  }
  for (const rule of beliefs) {
    const card = node("section", "rule");
    card.dataset.rule = rule.rule;
    const cells = spec
      ? rule.pattern.map(([cell, piece]) => `${describePiece(spec, piece)} in ${cellName(spec, cell)}`).join(", ")
      : rule.pattern.map(([cell, piece]) => `${cell}:${piece}`).join(" ");
    card.appendChild(node("h3", "", `Way to win ${rule.rule}: ${cells}`));
    for (const [component, vector] of Object.entries(rule.vectors)) {
      const entries = Object.entries(vector);
      if (!entries.length) continue;
      const group = node("div", "component");
      group.dataset.component = component;
      group.appendChild(node("div", "component-name", COMPONENT_NAMES[component] ?? component));
      entries.sort(([a], [b]) => (a === "None") - (b === "None"));
      for (const [position, value] of entries) group.appendChild(bar(spec, component, position, value));
      card.appendChild(group);
    }
    if (rule.conflicts.length) {
      const text = rule.conflicts.map((c) => `${c.component}/${c.position} (${c.yes} yes, ${c.no} no)`);
      card.appendChild(node("p", "conflict", `conflicting answers: ${text.join(", ")}`));
    }
    container.appendChild(card);
  }
}

// The tree comes as SVG from the server (the same picture as `showme demo --svg`); give it a
// viewBox so that it scales to the panel.
export function drawTree(container, svgText) {
  container.innerHTML = svgText || "<p class='muted'>Nothing learned yet.</p>";
  const svg = container.querySelector("svg");
  if (!svg) return;
  const w = svg.getAttribute("width"), h = svg.getAttribute("height");
  svg.setAttribute("viewBox", `0 0 ${w} ${h}`);
  svg.removeAttribute("width");
  svg.removeAttribute("height");
  svg.style.maxHeight = `${Math.max(220, Number(h))}px`;
}
