// A PNG of the report page of `cliffhop reproduce` as headless Chromium shows it:
//
//   CLIFFHOP_NODE_MODULES=<build>/web/node_modules \
//     node tests/web/report_screenshot.mjs PAGE.html OUT.png [--section ID] [--size 1280x1000]
//
// --section scrolls to a figure's section (fig09, fig12, ..., table-section) first. Fails
// (exit 1) if the page reports an error, a chart drew nothing or the picture is blank.
import { openPage, pngStats, fail, parsePageArgs, TestFailure } from "./lib/browser.mjs";

function parse(argv) {
  return parsePageArgs(argv, "report_screenshot.mjs PAGE.html OUT.png [options]",
    { size: [1280, 1000], section: null }, {
      "--section": (v, o) => { o.section = v; },
      "--size": (v, o) => { o.size = v.split("x").map(Number); },
    });
}

async function main() {
  const o = parse(process.argv.slice(2));
  const { page, context, errors, close } = await openPage(o.page, { width: o.size[0], height: o.size[1] });
  try {
    await page.waitForFunction(() => window.__cliffhopReport && (window.__cliffhopReport.ready || window.__cliffhopReport.error),
      null, { timeout: 120000 });
    const hook = await page.evaluate(() => window.__cliffhopReport);
    if (hook.error) fail(`the page reports: ${hook.error}`);
    const empty = hook.figures.filter((f) => f.views.some((v) => v.marks === 0));
    if (empty.length) fail(`charts drew nothing: ${empty.map((f) => f.id).join(", ")}`);
    if (o.section) {
      const found = await page.evaluate((id) => {
        const s = document.getElementById(id);
        if (!s) return false;
        window.scrollTo(0, s.getBoundingClientRect().top + window.scrollY - 8);
        return true;
      }, o.section);
      if (!found) fail(`no section '${o.section}' in the page`);
    }
    const png = await page.screenshot({ path: o.out });
    const stats = await pngStats(context, png, [251, 251, 250]);
    if (stats.nonBackground < 0.05 * stats.pixels) fail(`${o.out} is blank: ${JSON.stringify(stats)}`);
    if (errors.length) fail(errors.join("\n"));
    console.log(`wrote ${o.out} (${stats.width}x${stats.height}, ${stats.colours} colours)`);
  } finally {
    await close();
  }
}

main().catch((e) => {
  console.error(`report_screenshot: ${e instanceof TestFailure ? e.message : e.stack || e}`);
  process.exit(1);
});
