// The experimenter's page: every participant's progress, read again every two seconds
// with the link's token; it only reads, and opens no participant's session.

const $ = (id) => document.getElementById(id);
const token = new URLSearchParams(location.search).get("token") || "";

async function refresh() {
  try {
    const reply = await fetch(`/study/progress.json?token=${encodeURIComponent(token)}`, { cache: "no-store" });
    if (!reply.ok) { $("error").textContent = await reply.text(); return; }
    draw(await reply.json());
    $("error").textContent = "";
  } catch (error) {
    $("error").textContent = `The study server does not answer (${error.message}): trying again.`;
  }
}

function draw(progress) {
  $("study-name").textContent = `study ${progress.study}`;
  const done = progress.participants.filter((p) => p.finished === p.games.length).length;
  const started = progress.participants.filter((p) => p.games.some((g) => g.status !== "not started")).length;
  $("summary").textContent = `${progress.participants.length} participants: ${started} started, ${done} finished every game.`;
  $("participants").replaceChildren(...progress.participants.map((p) => {
    const row = document.createElement("tr");
    row.dataset.participant = p.participant;
    const games = p.games.map((g) => `${g.game}: ${g.status}${g.turn ? `, turn ${g.turn}` : ""}`).join("; ");
    for (const text of [p.participant, p.condition, `${p.finished} of ${p.games.length}`, games]) {
      const cell = document.createElement("td");
      cell.textContent = text;
      row.appendChild(cell);
    }
    return row;
  }));
}

refresh();
setInterval(refresh, 2000);
