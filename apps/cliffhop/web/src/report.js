// The report page of `cliffhop reproduce`: one section per figure of the paper with its
// Vega-Lite charts, drawn from the numbers the command embedded (the same as its CSVs), and the
// table of the paper's values against ours.
//
// Test hook: window.__cliffhopReport = { ready, error, figures: [{ id, label, views: [{ title,
// marks, svgElements, colours }] }], tableRows }, set once every chart has rendered (or one
// failed); colours holds the nominal colour scales as [value, colour] pairs.
import embed from "vega-embed";
import { chartsFor, rowsOf } from "./report/charts.js";

const hook = { ready: false, error: null, figures: [], tableRows: 0 };
window.__cliffhopReport = hook;

function el(tag, attrs = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

// Items of the marks a chart draws (its data marks, not axes, legends or titles), over every
// facet: what "the chart rendered something" means.
function countMarks(view) {
  // A mark node holds scene items; a group mark's items hold mark nodes of their own (facets,
  // layers, axes, legends). Data marks have role "mark"; axes and legends draw theirs inside
  // groups of roles "axis", "legend", "title".
  let n = 0;
  const visit = (mark) => {
    if (!mark || !mark.items) return;
    if (mark.marktype === "group") {
      if (mark.role === "axis" || mark.role === "legend" || mark.role === "title") return;
      for (const item of mark.items) for (const child of item.items || []) visit(child);
    } else if (mark.role === "mark") {
      n += mark.items.length;
    }
  };
  visit(view.scenegraph().root);
  return n;
}

// The chart's colour scales of nominal values: { color: [[value, colour], ...], fill: ... }.
function colourScales(view) {
  const out = {};
  for (const name of ["color", "fill"]) {
    let scale;
    try {
      scale = view.scale(name);
    } catch {
      continue;
    }
    if (!scale || typeof scale.domain !== "function") continue;
    const domain = scale.domain();
    if (domain.some((v) => typeof v !== "string")) continue;
    out[name] = domain.map((v) => [v, String(scale(v))]);
  }
  return out;
}

function paragraph(parent, what, text) {
  if (!text) return;
  const p = el("p");
  p.append(el("span", { class: "what" }, what), document.createTextNode(text));
  parent.append(p);
}

async function renderFigure(main, toc, fig) {
  const section = el("section", { class: "figure", id: fig.id });
  const h = el("h2");
  h.append(el("span", { class: "label" }, fig.label), document.createTextNode(fig.title));
  section.append(h);
  paragraph(section, "The paper:", fig.paper);
  paragraph(section, "Ours:", fig.method);
  paragraph(section, "Result:", fig.findings);
  const charts = el("div", { class: "charts" });
  section.append(charts);
  const links = el("p", { class: "csv" }, "Raw numbers: ");
  for (const d of fig.data) links.append(el("a", { href: d.file }, d.file));
  section.append(links);
  main.append(section);
  const li = el("li");
  li.append(el("a", { href: `#${fig.id}` }, `${fig.label}: ${fig.title}`));
  toc.append(li);

  const entry = { id: fig.id, label: fig.label, views: [] };
  hook.figures.push(entry);
  const data = Object.fromEntries(fig.data.map((d) => [d.name, rowsOf(d)]));
  for (const spec of chartsFor(fig, data)) {
    const div = el("div", { class: "chart" });
    charts.append(div);
    const result = await embed(div, spec, { renderer: "svg", actions: false });
    await result.view.runAsync();
    entry.views.push({
      title: typeof spec.title === "string" ? spec.title : spec.title?.text ?? "",
      marks: countMarks(result.view),
      svgElements: div.querySelectorAll("svg path, svg line, svg rect, svg circle, svg text").length,
      colours: colourScales(result.view),
    });
  }
}

function renderTable(rows) {
  const body = document.querySelector("#comparison tbody");
  for (const r of rows) {
    const tr = el("tr");
    if (r.difference === "agrees" || r.difference === "0" || r.difference === "none") tr.className = "agrees";
    else if (r.difference === "differs") tr.className = "differs";
    tr.append(el("td", {}, r.figure), el("td", {}, r.quantity), el("td", { class: "num" }, r.paper),
      el("td", {}, r.ours), el("td", { class: "num diff" }, r.difference), el("td", {}, r.why));
    body.append(tr);
  }
  hook.tableRows = body.children.length;
}

async function main() {
  const data = JSON.parse(document.getElementById("cliffhop-data").textContent);
  const m = data.meta;
  document.getElementById("meta").textContent =
    `Scenario ${m.scenario} (${m.robots} robots, ${m.body}), seed ${m.seed}, ` +
    `${m.monte_carlo_trials} Monte Carlo trials a row${m.quick ? ", --quick" : ""}; ` +
    `computed in ${Number(m.wall_time_s).toFixed(1)} s.`;
  const main = document.getElementById("figures");
  const toc = document.getElementById("toc");
  renderTable(data.table);
  for (const fig of data.figures) await renderFigure(main, toc, fig);
  const li = el("li");
  li.append(el("a", { href: "#table-section" }, "The paper's values and ours"));
  toc.append(li);
  hook.ready = true;
}

main().catch((e) => {
  hook.error = String(e && e.stack ? e.stack : e);
  const box = document.getElementById("error");
  box.style.display = "block";
  box.textContent = `The report could not be drawn: ${e}`;
});
