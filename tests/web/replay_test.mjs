// The replay page of `cliffhop simulate --html` in headless Chromium: it is self-contained,
// its data are the simulation's (against --csv), it renders (the WebGL canvas is not blank and
// the robots are where the page says they are), and the time slider, play, pause and the
// camera that follows a robot work.
//
//   CLIFFHOP=<build>/apps/cliffhop CLIFFHOP_NODE_MODULES=<build>/web/node_modules \
//     node tests/web/replay_test.mjs OUT_DIR
//
// Leaves the page and its screenshots in OUT_DIR. Exit code 0 when every check passes.
import { spawnSync } from "node:child_process";
import { mkdirSync, readFileSync, statSync, writeFileSync } from "node:fs";
import { join, resolve } from "node:path";
import { checker, fail, openPage, pngPixels, pngStats, TestFailure } from "./lib/browser.mjs";
import { robotColour } from "../../apps/cliffhop/web/src/palette.js";

const out = resolve(process.argv[2] ?? "replay-test");
mkdirSync(out, { recursive: true });
const bin = process.env.CLIFFHOP;
if (!bin) {
  console.error("set CLIFFHOP to the cliffhop binary");
  process.exit(2);
}
const t = checker("replay");

// Run cliffhop; its stdout. Any exit code but those in `ok` fails the test.
function cliffhop(args, ok = [0]) {
  const r = spawnSync(bin, args, { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
  if (!ok.includes(r.status)) fail(`cliffhop ${args.join(" ")} exited ${r.status}: ${r.stderr}`);
  return r.stdout;
}

// The page's data, read from the file as a script would (independent of the page's code).
function pageData(html) {
  const m = html.match(/<script type="application\/json" id="cliffhop-data">([\s\S]*?)<\/script>/);
  if (!m) fail("no cliffhop-data script in the page");
  return JSON.parse(m[1]);
}
function undelta(a, scale) {
  let v = 0;
  return a.map((d) => (v += d) * scale);
}
function tracks(data) {
  return {
    t: undelta(data.t_ms, 1e-3),
    robots: data.robot_tracks.map((r) => [undelta(r.x_mm, 1e-3), undelta(r.y_mm, 1e-3), undelta(r.z_mm, 1e-3)]),
  };
}
// Robot k at time s, linear between samples.
function interpolate(tr, k, s) {
  const { t } = tr;
  let i = 0;
  while (i + 2 < t.length && t[i + 1] <= s) ++i;
  const f = Math.min(1, Math.max(0, (s - t[i]) / (t[i + 1] - t[i])));
  return tr.robots[k].map((c) => c[i] + f * (c[i + 1] - c[i]));
}
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - (b[2] ?? 0));

async function main() {
  // A short climb with a slip, so that a fall and a recovery are in it.
  const plan = join(out, "plan.json");
  const html = join(out, "replay.html");
  const csv = join(out, "replay.csv");
  const started = Date.now();
  cliffhop(["plan", "--planner", "fixed-gait", "--goal-height", "2.5", "--out", plan]);
  const summary = JSON.parse(cliffhop(["simulate", plan, "--fail-grip", "robot=4,hop=1", "--csv", csv,
    "--html", html, "--json"]));
  console.log(`plan + simulate: ${((Date.now() - started) / 1000).toFixed(1)} s`);
  t.check("simulate reports the page", summary.html_file === html, JSON.stringify(summary.html_file));

  // The file: self-contained, and its data are the simulation's.
  const text = readFileSync(html, "utf8");
  t.check("page is one file: no external scripts, styles or links",
    !/<script[^>]+src=|<link[^>]+href=|https?:\/\/[^"'\s]*\.(js|css)\b/i.test(text));
  console.log(`page: ${statSync(html).size} bytes`);
  const data = pageData(text);
  t.check("data schema", data.cliffhop_replay === 1 && data.robots === 4 && data.robot_tracks.length === 4,
    JSON.stringify({ v: data.cliffhop_replay, robots: data.robots }));
  const tr = tracks(data);
  const rows = readFileSync(csv, "utf8").trim().split("\n").slice(1).map((l) => l.split(",").map(Number));
  t.check("one instant per simulated sample", rows.length === tr.t.length, `${rows.length} vs ${tr.t.length}`);
  let worst = 0;
  rows.forEach((row, i) => {
    worst = Math.max(worst, Math.abs(row[0] - tr.t[i]));
    for (let k = 0; k < 4; ++k) {
      for (let c = 0; c < 3; ++c) worst = Math.max(worst, Math.abs(row[1 + 3 * k + c] - tr.robots[k][c][i]));
    }
  });
  t.check("positions and times are the simulation's to 0.5 mm / 0.5 ms", worst <= 5.0001e-4, `worst ${worst}`);
  const recoveries = data.flights.filter((f) => f.kind === "recovery");
  t.check("the slip, its recovery hop and its events are in the data",
    recoveries.length === 1 && recoveries[0].robot === 4 &&
    data.events.some((e) => e.kind === "slip" && e.robot === 4) && data.events.some((e) => e.kind === "gripped"),
    JSON.stringify(data.events));
  t.check("8 planned hops with their thrust", data.flights.filter((f) => f.kind === "hop" && f.thrust.length > 1).length === 8);
  // At each planned touchdown the robot is where the simulation put it, and it flew up.
  const rose = data.flights.filter((f) => f.kind === "hop").every((f) => {
    const a = interpolate(tr, f.robot - 1, f.t0);
    const b = interpolate(tr, f.robot - 1, f.t1);
    return b[2] - a[2] > 1.0;
  });
  t.check("every planned hop climbs more than 1 m between its take-off and touchdown", rose);

  const { page, context, errors, close } = await openPage(html, { width: 1280, height: 800 });
  try {
    await page.waitForFunction(() => window.__cliffhopReplay && (window.__cliffhopReplay.ready || window.__cliffhopReplay.error),
      null, { timeout: 60000 });
    const hook = await page.evaluate(() => ({ ready: window.__cliffhopReplay.ready, error: window.__cliffhopReplay.error }));
    if (!hook.ready) fail(`the page did not start: ${hook.error}`);
    await page.waitForFunction(() => window.__cliffhopReplay.frames() >= 1, null, { timeout: 30000 });
    const info = await page.evaluate(() => window.__cliffhopReplay.renderInfo());
    t.check("three.js drew triangles", info.triangles > 100, JSON.stringify(info));
    const bg = await page.evaluate(() => window.__cliffhopReplay.background);
    const { t0, t1 } = await page.evaluate(() => ({ t0: window.__cliffhopReplay.t0, t1: window.__cliffhopReplay.t1 }));
    t.check("the time line spans the climb", Math.abs(t1 - summary.time_s) < 0.01 && t0 === 0, `${t0}..${t1} vs ${summary.time_s}`);

    // Not blank: the canvas alone (the panels hidden) is mostly cliff, in many shades.
    const shoot = async (name) => {
      await page.evaluate(() => document.querySelectorAll(".panel").forEach((p) => (p.style.visibility = "hidden")));
      const png = await page.screenshot({ path: join(out, name) });
      await page.evaluate(() => document.querySelectorAll(".panel").forEach((p) => (p.style.visibility = "")));
      return png;
    };
    const before = await shoot("replay-start.png");
    const stats = await pngStats(context, before, bg);
    t.check("the WebGL canvas is not blank (over 30 % of it not background)", stats.nonBackground > 0.3 * stats.pixels,
      JSON.stringify(stats));
    t.check("and shaded (over 200 colours)", stats.colours > 200, JSON.stringify(stats));

    // Each robot is drawn where the page says it is: its colour at its centre on screen.
    const colours = [0, 1, 2, 3].map((k) => robotColour(k).match(/[0-9a-f]{2}/gi).map((x) => parseInt(x, 16)));
    const screen0 = await page.evaluate(() => [0, 1, 2, 3].map((k) => window.__cliffhopReplay.robotScreen(k)));
    const px = await pngPixels(context, before, screen0.map(([x, y]) => [x, y]));
    px.forEach((p, k) => {
      // Shading changes brightness, not which robot a colour is nearest to.
      const norm = (c) => {
        const s = c[0] + c[1] + c[2] + 1;
        return [c[0] / s, c[1] / s, c[2] / s];
      };
      const q = norm(p);
      const nearest = colours.map((c) => dist(norm(c), q)).reduce((best, v, i, a) => (v < a[best] ? i : best), 0);
      t.check(`robot ${k + 1} is drawn at its place on screen in its colour`, nearest === k,
        `pixel ${p} at ${screen0[k].map((v) => v.toFixed(0))}`);
    });

    // Scrub with the mouse, the camera fixed: the robots move up, on screen and in the scene.
    await page.selectOption("#follow", "free");
    const world0 = await page.evaluate(() => [0, 1, 2, 3].map((k) => window.__cliffhopReplay.robotWorld(k)));
    const box = await page.locator("#scrub").boundingBox();
    await page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2);
    await page.waitForTimeout(200);
    const s1 = await page.evaluate(() => window.__cliffhopReplay.time());
    t.check("clicking the slider at 3/4 moves the time there", Math.abs((s1 - t0) / (t1 - t0) - 0.75) < 0.03, `t = ${s1}`);
    const world1 = await page.evaluate(() => [0, 1, 2, 3].map((k) => window.__cliffhopReplay.robotWorld(k)));
    const screen1 = await page.evaluate(() => [0, 1, 2, 3].map((k) => window.__cliffhopReplay.robotScreen(k)));
    let off = 0;
    for (let k = 0; k < 4; ++k) off = Math.max(off, dist(world1[k], interpolate(tr, k, s1)));
    t.check("the robots are where the data put them at that time (1 mm)", off < 1e-3, `off by ${off} m`);
    const rise = world1.map((p, k) => p[2] - world0[k][2]);
    t.check("every robot has climbed since the start", rise.every((r) => r > 1.0), JSON.stringify(rise));
    const up = screen1.map((p, k) => screen0[k][1] - p[1]);
    t.check("and moved up on the screen", up.every((v) => v > 20), JSON.stringify(up));
    const after = await shoot("replay-scrubbed.png");
    const moved = await pngStats(context, after, bg);
    t.check("the scrubbed frame still renders", moved.nonBackground > 0.3 * moved.pixels, JSON.stringify(moved));
    t.check("and differs from the first", Buffer.compare(before, after) !== 0);

    // Back to the start with the keyboard-free API, then follow robot 2 across the slip.
    await page.selectOption("#follow", "1");
    const slip = data.events.find((e) => e.kind === "slip").t;
    await page.evaluate((s) => window.__cliffhopReplay.setTime(s), slip - 2);
    await page.waitForTimeout(100);
    const f0 = await page.evaluate(() => [0, 1, 2, 3].map((k) => window.__cliffhopReplay.robotScreen(k)));
    await page.evaluate((s) => window.__cliffhopReplay.setTime(s), slip + 3);
    await page.waitForTimeout(100);
    const f1 = await page.evaluate(() => [0, 1, 2, 3].map((k) => window.__cliffhopReplay.robotScreen(k)));
    t.check("following robot 2 keeps it still on screen", dist(f0[1], f1[1]) < 2, `${f0[1]} -> ${f1[1]}`);
    t.check("while robot 4 falls below it", f1[3][1] - f0[3][1] > 20, `${f0[3]} -> ${f1[3]}`);
    const status = await page.textContent("#status");
    t.check("the status line tells of the slip", /robot 4 fails to grip/.test(status), status);

    // Play and pause.
    await page.evaluate(() => window.__cliffhopReplay.setTime(0));
    await page.click("#play");
    await page.waitForTimeout(1500);
    await page.click("#play");
    const p1 = await page.evaluate(() => window.__cliffhopReplay.time());
    await page.waitForTimeout(500);
    const p2 = await page.evaluate(() => window.__cliffhopReplay.time());
    t.check("play advances the time", p1 > 0.3, `t = ${p1}`);
    t.check("pause stops it", p2 === p1, `${p1} -> ${p2}`);
    const label = await page.textContent("#play");
    t.check("the button says Play again", label === "Play", label);

    await page.evaluate((s) => window.__cliffhopReplay.setTime(s), slip + 3);
    await page.waitForTimeout(100);
    await page.screenshot({ path: join(out, "replay.png") });
    t.check("no errors, no requests outside the page", errors.length === 0, errors.join("\n"));
  } finally {
    await close();
  }
  await terrainPage();
}

// A plan on a generated cliff: the page draws the terrain's height field, under the robots.
async function terrainPage() {
  const bt = join(out, "cliff.bt");
  const plan = join(out, "cliff-plan.json");
  const html = join(out, "cliff-replay.html");
  cliffhop(["terrain", "generate", "--out", bt, "--width", "8", "--height", "12", "--seed", "3"]);
  cliffhop(["plan", "--terrain", bt, "--goal-height", "3", "--site-radius", "0.5", "--out", plan]);
  // The simulation flies a terrain's plan on the flat wall, and may end off a site (exit 3):
  // the replay shows that too.
  cliffhop(["simulate", plan, "--html", html], [0, 3]);
  const data = pageData(readFileSync(html, "utf8"));
  const ter = data.terrain;
  t.check("the plan's terrain is in the page as a height field",
    ter.kind === "height_field" && ter.file === bt && ter.nx * ter.nz === ter.h_mm.length && ter.nx > 10 && ter.nz > 10,
    JSON.stringify({ kind: ter.kind, file: ter.file, nx: ter.nx, nz: ter.nz }));
  // Each robot starts gripping the rock: its centre a radius or so out of the surface.
  const h = undelta(ter.h_mm, 1e-3);
  const gaps = data.start_m.map(([x, y, z]) => {
    const i = Math.round((x - ter.x0) / ter.spacing);
    const k = Math.round((z - ter.z0) / ter.spacing);
    return y - h[k * ter.nx + i];
  });
  t.check("the robots start on the drawn surface", gaps.every((g) => g > 0 && g < 2.5 * data.robot_radius_m),
    JSON.stringify(gaps));
  const { page, context, errors, close } = await openPage(html, { width: 960, height: 600 });
  try {
    await page.waitForFunction(() => window.__cliffhopReplay && (window.__cliffhopReplay.ready || window.__cliffhopReplay.error),
      null, { timeout: 60000 });
    const err = await page.evaluate(() => window.__cliffhopReplay.error);
    if (err) fail(`the terrain page did not start: ${err}`);
    const info = await page.evaluate(() => window.__cliffhopReplay.renderInfo());
    t.check("the terrain page drew the surface's triangles", info.triangles > 2 * (ter.nx - 1) * (ter.nz - 1),
      JSON.stringify(info));
    await page.evaluate(() => document.querySelectorAll(".panel").forEach((p) => (p.style.visibility = "hidden")));
    const png = await page.screenshot({ path: join(out, "cliff-replay.png") });
    const bg = await page.evaluate(() => window.__cliffhopReplay.background);
    const stats = await pngStats(context, png, bg);
    t.check("the terrain page is not blank", stats.nonBackground > 0.1 * stats.pixels && stats.colours > 200,
      JSON.stringify(stats));
    t.check("the terrain page: no errors", errors.length === 0, errors.join("\n"));
  } finally {
    await close();
  }
}

const started = Date.now();
main()
  .catch((e) => {
    if (e instanceof TestFailure) t.check("(stopped)", false, e.message);
    else t.check("(stopped)", false, e.stack || String(e));
  })
  .finally(() => {
    console.log(`browser test: ${((Date.now() - started) / 1000).toFixed(1)} s; pages and screenshots in ${out}`);
    process.exit(t.done() ? 0 : 1);
  });
