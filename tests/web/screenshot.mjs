// A PNG of a replay page (cliffhop simulate --html) as headless Chromium shows it:
//
//   CLIFFHOP_NODE_MODULES=<build>/web/node_modules \
//     node tests/web/screenshot.mjs PAGE.html OUT.png [--time S | --fraction F]
//       [--follow formation|free|N] [--size 1280x800] [--orbit AZIMUTH_DEG,ELEVATION_DEG,DISTANCE_M]
//
// --time picks the instant [s] (default: --fraction 0.5 of the climb), --follow the camera
// (robot N is 1-based), --orbit turns the camera about what it follows. Fails (exit 1) if the
// page reports an error or renders nothing but background.
import { openPage, pngStats, fail, parsePageArgs, TestFailure } from "./lib/browser.mjs";

function parse(argv) {
  return parsePageArgs(argv, "screenshot.mjs PAGE.html OUT.png [options]",
    { follow: "formation", size: [1280, 800], fraction: 0.5 }, {
      "--time": (v, o) => { o.time = Number(v); },
      "--fraction": (v, o) => { o.fraction = Number(v); },
      "--follow": (v, o) => { o.follow = v; },
      "--size": (v, o) => { o.size = v.split("x").map(Number); },
      "--orbit": (v, o) => { o.orbit = v.split(",").map(Number); },
    });
}

async function main() {
  const o = parse(process.argv.slice(2));
  const { page, context, errors, close } = await openPage(o.page, { width: o.size[0], height: o.size[1] });
  try {
    await page.waitForFunction(() => window.__cliffhopReplay && (window.__cliffhopReplay.ready || window.__cliffhopReplay.error),
      null, { timeout: 60000 });
    const err = await page.evaluate(() => window.__cliffhopReplay.error);
    if (err) fail(`the page reports: ${err}`);
    const follow = /^[0-9]+$/.test(o.follow) ? String(Number(o.follow) - 1) : o.follow;
    await page.evaluate(({ follow, time, fraction, orbit }) => {
      const r = window.__cliffhopReplay;
      r.setFollow(follow);
      r.setTime(time ?? r.t0 + fraction * (r.t1 - r.t0));
      if (orbit) r.orbit(...orbit);
      r.setTime(r.time());
    }, { follow, time: o.time, fraction: o.fraction, orbit: o.orbit });
    // Two animation frames: whatever the camera's moves left to draw is drawn.
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const png = await page.screenshot({ path: o.out });
    const bg = await page.evaluate(() => window.__cliffhopReplay.background);
    const stats = await pngStats(context, png, bg);
    if (stats.nonBackground < 0.05 * stats.pixels) fail(`${o.out} is blank: ${JSON.stringify(stats)}`);
    if (errors.length) fail(errors.join("\n"));
    console.log(`wrote ${o.out} (${stats.width}x${stats.height}, ${stats.colours} colours)`);
  } finally {
    await close();
  }
}

main().catch((e) => {
  console.error(`screenshot: ${e instanceof TestFailure ? e.message : e.stack || e}`);
  process.exit(1);
});
