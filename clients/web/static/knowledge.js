// What the robot knows, redrawn as each event commits: the belief vectors of eq. (1) as
// bars (the paper's Figure 3) and the learned extensive-form tree (Figure 4).

const COMPONENT_NAMES = {
  property: "Property", permute: "Permute", translate: "Translate", rotate: "Rotate",
  other_player: "OtherPlayer", coordinate: "Coordinate",
};

function node(tag, cls, text) {
  const n = document.createElement(tag);
  if (cls) n.className = cls;
  if (text !== undefined) n.textContent = text;
  return n;
}

function bar(position, value) {
  const row = node("div", "bar-row");
  row.appendChild(node("span", "bar-label", position));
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

export function drawBeliefs(container, beliefs) {
  container.replaceChildren();
  if (!beliefs.length) {
    container.appendChild(node("p", "muted", "No rule yet: every vector has its mass on None."));
    return;
  }
  for (const rule of beliefs) {
    const card = node("section", "rule");
    card.dataset.rule = rule.rule;
    const cells = rule.pattern.map(([cell, piece]) => `${cell}:${piece}`).join(" ");
    card.appendChild(node("h4", "", `Rule ${rule.rule}: pattern ${cells}, pivot ${rule.pivot}`));
    for (const [component, vector] of Object.entries(rule.vectors)) {
      const entries = Object.entries(vector);
      if (!entries.length) continue;
      const group = node("div", "component");
      group.dataset.component = component;
      group.appendChild(node("div", "component-name", COMPONENT_NAMES[component] ?? component));
      entries.sort(([a], [b]) => (a === "None") - (b === "None"));
      for (const [position, value] of entries) group.appendChild(bar(position, value));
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
