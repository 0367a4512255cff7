// The report of `cliffhop reproduce` in headless Chromium: the command writes every figure of
// the paper's list with its CSV, the page is self-contained, every figure's charts render
// (the page's hook counts their data marks in Vega's scene graph, and every data mark of every
// chart is drawn in the SVG with a nonzero size), the robots have the replay's colours, the
// comparison table has its rows, and the page is not blank.
//
//   CLIFFHOP=<build>/apps/cliffhop CLIFFHOP_NODE_MODULES=<build>/web/node_modules \
//     node tests/web/report_test.mjs OUT_DIR
//
// Runs `cliffhop reproduce --quick --out OUT_DIR/report` and leaves the report and a screenshot
// in OUT_DIR. Exit code 0 when every check passes.
import { spawnSync } from "node:child_process";
import { existsSync, mkdirSync, readFileSync, rmSync } from "node:fs";
import { join, resolve } from "node:path";
import { checker, fail, openPage, pngStats, TestFailure } from "./lib/browser.mjs";
import { robotColour } from "../../apps/cliffhop/web/src/palette.js";

const out = resolve(process.argv[2] ?? "report-test");
mkdirSync(out, { recursive: true });
const bin = process.env.CLIFFHOP;
if (!bin) {
  console.error("set CLIFFHOP to the cliffhop binary");
  process.exit(2);
}
const t = checker("report");

// Every result of the list: Figs. 3, 4, 8-15, eq. 2, eqs. 3-4 and the headline numbers.
const EXPECTED = ["fig03", "fig04", "eq02", "eq03", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13",
  "fig14", "fig15", "sec5"];

// In the page: the data marks of one chart (Vega's SVG draws mark `name` of type `type` as
// <g class="mark-<type> role-mark <name>">, one per facet cell; axes, legends, titles and
// headers have other roles), each with its elements, how many are placed (a finite bounding
// box, not a point: a bar of value 0 is a flat box, one of NaN height none) and how many drawn
// (a box of nonzero width and height; for lines and rules, width or height).
function dataMarksDrawn(chart) {
  const marks = new Map();
  for (const g of chart.querySelectorAll("svg g.role-mark")) {
    const classes = [...g.classList];
    const type = (classes.find((c) => c.startsWith("mark-")) ?? "mark-?").slice(5);
    if (type === "group") continue;
    const name = classes.find((c) => !c.startsWith("mark-") && !c.startsWith("role-")) ?? type;
    const m = marks.get(name) ?? { name, type, items: 0, placed: 0, drawn: 0 };
    const thin = type === "line" || type === "rule" || type === "trail";
    for (const e of g.children) {
      m.items += 1;
      const b = e.getBBox();
      const placed = [b.x, b.y, b.width, b.height].every(Number.isFinite) && (b.width > 0 || b.height > 0);
      if (placed) m.placed += 1;
      if (placed && (thin || (b.width > 0 && b.height > 0))) m.drawn += 1;
    }
    marks.set(name, m);
  }
  return [...marks.values()];
}

async function main() {
  const dir = join(out, "report");
  rmSync(dir, { recursive: true, force: true });
  const started = Date.now();
  const r = spawnSync(bin, ["reproduce", "--quick", "--out", dir, "--json"],
    { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
  const seconds = (Date.now() - started) / 1000;
  console.log(`reproduce --quick: ${seconds.toFixed(1)} s`);
  if (r.status !== 0) fail(`cliffhop reproduce exited ${r.status}: ${r.stderr}`);
  const summary = JSON.parse(r.stdout);
  const progress = r.stderr.trim().split("\n").filter((l) => /^\[\d+\/\d+\] /.test(l));
  t.check("progress lines on stderr, one a step", progress.length >= EXPECTED.length - 1 &&
    /^\[1\/\d+\] Fig\. 3/.test(progress[0]), progress.join(" | "));
  const ids = summary.figures.map((f) => f.id);
  t.check("every figure of the list is computed", EXPECTED.every((id) => ids.includes(id)),
    `got ${ids.join(",")}`);
  t.check("the summary names the page", summary.index_html === join(dir, "index.html"), summary.index_html);

  // The CSVs: one or more a figure, a header row with units, rows of numbers.
  for (const f of summary.figures) {
    for (const name of f.csv) {
      const file = join(dir, name);
      if (!t.check(`${name} written`, existsSync(file))) continue;
      const lines = readFileSync(file, "utf8").trim().split("\n");
      const header = lines[0].split(",");
      // Names of quantities carry their SI unit (_m, _s, _n, ...); counts and fractions none.
      const units = /_(m|s|n|kg|deg|m2|m_s2|m_s)$/;
      const unitless = /^(hop|source|body|gravity_model|lifts|escapes|friction|node|snapshot|tethers|tether|model|robots|failing|spines|trials|failures|p_fail|ci_low|ci_high|feasible|links|fitness|count|hops_per_robot|[a-z]+_norm)$/;
      t.check(`${name} has a header row, every column with its unit or unitless, and rows`,
        lines.length > 1 && header.every((h) => units.test(h) || unitless.test(h)), lines[0]);
    }
  }
  t.check("table.csv written", existsSync(join(dir, "table.csv")));

  const html = join(dir, "index.html");
  const text = readFileSync(html, "utf8");
  t.check("page is one file: no external scripts, styles or links",
    !/<script[^>]+src=|<link[^>]+href=/i.test(text));

  const { page, context, errors, close } = await openPage(html, { width: 1280, height: 900 });
  try {
    await page.waitForFunction(() => window.__cliffhopReport && (window.__cliffhopReport.ready || window.__cliffhopReport.error),
      null, { timeout: 120000 });
    const hook = await page.evaluate(() => window.__cliffhopReport);
    if (!hook.ready) fail(`the page did not render: ${hook.error}`);
    for (const id of EXPECTED) {
      const fig = hook.figures.find((f) => f.id === id);
      if (!t.check(`${id} has a section with charts`, fig && fig.views.length > 0, JSON.stringify(fig))) continue;
      fig.views.forEach((v, i) => {
        t.check(`${fig.label} chart ${i + 1} ("${v.title}") drew its data (${v.marks} marks)`,
          v.marks > 0 && v.svgElements > 10, JSON.stringify(v));
      });
      // Each data mark of each chart is drawn, not only present: every SVG element of it is
      // placed on the page and some have a nonzero size (a bar of NaN height is an element too).
      const drawn = await page.$$eval(`section#${id} .chart`,
        (charts, source) => charts.map(new Function(`return ${source}`)()), dataMarksDrawn.toString());
      drawn.forEach((marks, i) => {
        for (const m of marks) {
          t.check(`${fig.label} chart ${i + 1}: its ${m.type} mark ${m.name} places all ${m.items} items and ` +
            `draws ${m.drawn} with a nonzero size`, m.items > 0 && m.placed === m.items && m.drawn > 0, JSON.stringify(m));
        }
        t.check(`${fig.label} chart ${i + 1} has data marks`, marks.length > 0, JSON.stringify(marks));
      });
      const section = await page.$(`section#${id}`);
      const box = section && (await section.boundingBox());
      t.check(`${id} section is laid out`, box && box.height > 150, JSON.stringify(box));
    }
    // Robot k has the colour of the palette the replay draws it in, on every chart that shows it.
    let robotScales = 0;
    for (const fig of hook.figures) {
      fig.views.forEach((v, i) => {
        for (const [scale, pairs] of Object.entries(v.colours ?? {})) {
          const robots = pairs.filter(([name]) => /^robot \d+$/.test(name));
          if (robots.length === 0) continue;
          robotScales += 1;
          const wrong = robots.filter(([name, c]) => c.toLowerCase() !== robotColour(Number(name.slice(6)) - 1));
          t.check(`${fig.label} chart ${i + 1}: the ${scale} of each robot is its colour in the replay`,
            wrong.length === 0, JSON.stringify(wrong));
        }
      });
    }
    t.check("the charts of Figs. 9-11 colour the robots (scales found)", robotScales >= 4, String(robotScales));
    t.check("the comparison table has every row", hook.tableRows === summary.table.length && hook.tableRows >= 20,
      `${hook.tableRows} rows in the page, ${summary.table.length} in the summary`);
    const cells = await page.$$eval("#comparison tbody tr", (rows) => rows.map((r) => r.children.length));
    t.check("each row has paper, ours, difference and why", cells.every((n) => n === 6), JSON.stringify(cells));
    const link = await page.$eval("section#fig12 .csv a", (a) => a.getAttribute("href"));
    t.check("figures link their CSV", link === "fig12.csv", link);

    // Not blank: a screenshot of a chart-heavy stretch of the page.
    await page.$eval("section#fig09", (s) => s.scrollIntoView());
    const png = await page.screenshot({ path: join(out, "report.png") });
    const stats = await pngStats(context, png, [251, 251, 250]);
    t.check("the page is not blank (over 3 % of a screen is not background, in many colours)",
      stats.nonBackground > 0.03 * stats.pixels && stats.colours > 50, JSON.stringify(stats));
    t.check("no errors, no requests outside the page", errors.length === 0, errors.join("\n"));
  } finally {
    await close();
  }
}

main()
  .then(() => process.exit(t.done() ? 0 : 1))
  .catch((e) => {
    console.error(e instanceof TestFailure ? `FAIL ${e.message}` : e.stack || e);
    t.done();
    process.exit(1);
  });
