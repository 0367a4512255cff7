// Headless Chromium for the page tests: Debian's chromium driven by playwright-core, with a
// fresh profile, no network and no browser download. Shared by every tests/web/*_test.mjs.
//
// Environment:
//   CLIFFHOP_NODE_MODULES  node_modules holding playwright-core (<build>/web/node_modules,
//                          installed by the build's `npm ci`); required
//   CLIFFHOP_CHROMIUM      the browser (default /usr/bin/chromium, Debian's package)
//   CLIFFHOP_CHROMIUM_ARGS more command-line switches for it, space-separated (debugging)
import { createRequire } from "node:module";
import { existsSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

export class TestFailure extends Error {}

export function fail(message) {
  throw new TestFailure(message);
}

function playwright() {
  const modules = process.env.CLIFFHOP_NODE_MODULES;
  if (!modules || !existsSync(join(modules, "playwright-core"))) {
    fail(`playwright-core not found: set CLIFFHOP_NODE_MODULES to the build's web/node_modules ` +
      `(got '${modules ?? ""}'; building cliffhop runs its npm ci)`);
  }
  return createRequire(join(resolve(modules), "noop.js"))("playwright-core");
}

// The command line of a page tool: two positional arguments (the page and the PNG, as o.page
// and o.out) and options, each "--name value" handled by options["--name"](value, o).
export function parsePageArgs(argv, usage, defaults, options) {
  const o = { ...defaults };
  const pos = [];
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (Object.hasOwn(options, a)) {
      if (i + 1 >= argv.length) fail(`${a} needs a value`);
      options[a](argv[++i], o);
    } else if (a.startsWith("--")) {
      fail(`unknown option ${a}`);
    } else {
      pos.push(a);
    }
  }
  if (pos.length !== 2) fail(`usage: ${usage}`);
  [o.page, o.out] = pos;
  return o;
}

export function chromiumPath() {
  const exe = process.env.CLIFFHOP_CHROMIUM || "/usr/bin/chromium";
  if (!existsSync(exe)) {
    fail(`no browser at ${exe}: install Debian's chromium (scripts/install-deps does), ` +
      `or set CLIFFHOP_CHROMIUM`);
  }
  return exe;
}

// Software WebGL (SwiftShader through ANGLE): no GPU is needed, and every machine renders alike.
export const CHROMIUM_ARGS = [
  "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
  "--mute-audio", "--disable-dev-shm-usage",
];

/**
 * Open the page at `file` in a new headless Chromium. Returns {page, context, errors, close}:
 * `errors` collects uncaught exceptions, console errors and any request that would leave the
 * file (all refused: a page must be self-contained).
 */
export async function openPage(file, { width = 1280, height = 800 } = {}) {
  const { chromium } = playwright();
  const profile = mkdtempSync(join(tmpdir(), "cliffhop-chromium-"));
  let context;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath(),
      headless: true,
      args: [...CHROMIUM_ARGS, ...(process.env.CLIFFHOP_CHROMIUM_ARGS || "").split(" ").filter(Boolean)],
      viewport: { width, height },
      deviceScaleFactor: 1,
      timeout: 60000,
    });
  } catch (e) {
    rmSync(profile, { recursive: true, force: true });
    fail(`chromium did not start: ${e.message}`);
  }
  const errors = [];
  const page = context.pages()[0] ?? (await context.newPage());
  page.on("pageerror", (e) => errors.push(`uncaught: ${e.stack || e}`));
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(`console: ${m.text()}`);
  });
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith("file:") || url.startsWith("data:") || url === "about:blank") return route.continue();
    errors.push(`request outside the page: ${url}`);
    return route.abort();
  });
  await page.goto(pathToFileURL(file).href, { waitUntil: "load", timeout: 60000 });
  return {
    page,
    context,
    errors,
    close: async () => {
      await context.close().catch(() => {});
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * Pixel statistics of a PNG (a screenshot): how many pixels differ from `background` [r, g, b]
 * by more than `tolerance` in some channel, and how many distinct colours (6 bits a channel)
 * there are. Decoded by the browser in a blank page of `context`.
 */
export async function pngStats(context, png, background, tolerance = 12) {
  const blank = await context.newPage();
  try {
    return await blank.evaluate(async ({ b64, bg, tol }) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      const px = g.getImageData(0, 0, c.width, c.height).data;
      let other = 0;
      const colours = new Set();
      for (let i = 0; i < px.length; i += 4) {
        const r = px[i];
        const gg = px[i + 1];
        const b = px[i + 2];
        if (Math.abs(r - bg[0]) > tol || Math.abs(gg - bg[1]) > tol || Math.abs(b - bg[2]) > tol) ++other;
        colours.add(((r >> 2) << 12) | ((gg >> 2) << 6) | (b >> 2));
      }
      return { width: c.width, height: c.height, pixels: c.width * c.height, nonBackground: other,
        colours: colours.size };
    }, { b64: png.toString("base64"), bg: background, tol: tolerance });
  } finally {
    await blank.close();
  }
}

/** Colour [r, g, b] of the pixel (x, y) of a PNG, decoded as in pngStats. */
export async function pngPixels(context, png, points) {
  const blank = await context.newPage();
  try {
    return await blank.evaluate(async ({ b64, pts }) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      return pts.map(([x, y]) => Array.from(g.getImageData(Math.round(x), Math.round(y), 1, 1).data.slice(0, 3)));
    }, { b64: png.toString("base64"), pts: points });
  } finally {
    await blank.close();
  }
}

/** A tiny check runner: each check prints PASS or FAIL; the summary line is "N passed, M failed". */
export function checker(name) {
  let passed = 0;
  let failed = 0;
  return {
    check(what, ok, detail = "") {
      if (ok) {
        ++passed;
        console.log(`ok   ${what}`);
      } else {
        ++failed;
        console.log(`FAIL ${what}${detail ? `: ${detail}` : ""}`);
      }
      return ok;
    },
    done() {
      console.log(`${name}: ${passed} passed, ${failed} failed`);
      return failed === 0;
    },
  };
}
