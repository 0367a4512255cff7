// The replay page of `cliffhop simulate --html`: the climb over time in three.js, with play,
// pause, a time slider, speed, and a camera that follows the formation or one robot.
//
// For tests, window.__cliffhopReplay holds the page's state (tests/web/replay_test.mjs):
//   ready, error, robots, t0, t1, time(), setTime(t), play(), pause(), playing(),
//   setFollow(mode), orbit(azimuth, elevation, distance), robotWorld(k), robotScreen(k),
//   tetherState(), renderInfo(), background.
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { decode } from "./replay/data.js";
import { ReplayScene, PATH_COLOURS, TETHER_SLACK, TETHER_TAUT, BACKGROUND } from "./replay/scene.js";
import { robotColour } from "./palette.js";

const $ = (id) => document.getElementById(id);
const SPEEDS = [0.25, 0.5, 1, 2, 5, 10, 30, 100];

function fmt(v, digits = 1) {
  return Number(v).toFixed(digits);
}

function escapeText(s) {
  const e = document.createElement("span");
  e.textContent = s;
  return e.innerHTML;
}

function legend(d) {
  const rows = [];
  d.robots.forEach((_, k) => {
    rows.push(`<div><span class="sw" style="background:${robotColour(k)}"></span>robot ${k + 1}</div>`);
  });
  if (d.hub) rows.push(`<div><span class="sw" style="background:#d0d4da;width:8px;height:8px;margin:0 3px"></span>hub</div>`);
  rows.push(`<div><span class="ln" style="background:${TETHER_SLACK}"></span>tether, slack</div>`);
  rows.push(`<div><span class="ln" style="background:linear-gradient(90deg,${TETHER_TAUT[0]},${TETHER_TAUT[1]})"></span>taut, to its stop</div>`);
  rows.push(`<div><span class="ln" style="background:#bbb"></span>hop flown</div>`);
  rows.push(`<div><span class="ln" style="background:${PATH_COLOURS.fall}"></span>fall, hanging</div>`);
  rows.push(`<div><span class="ln" style="background:${PATH_COLOURS.recovery}"></span>recovery hop</div>`);
  rows.push(`<div><span class="ln" style="background:#ffb347;height:8px;width:10px;margin:0 4px;clip-path:polygon(0 0,100% 50%,0 100%)"></span>planned thrust</div>`);
  $("legend").innerHTML = rows.join("");
}

function main() {
  const raw = JSON.parse($("cliffhop-data").textContent);
  const d = decode(raw);
  const s = d.summary;
  const n = d.robots.length;
  $("subtitle").textContent = `${n} robots on ${raw.body} (${raw.scenario}), ${s.planner}: ` +
    `${s.succeeded ? "climbed" : "FAILED after"} ${fmt(s.height_m, 2)} m of ${fmt(s.planned_height_m, 2)} m ` +
    `in ${fmt(s.time_s)} s, ${s.hops} hop${s.hops === 1 ? "" : "s"}` + (s.recovery_hops ? ` + ${s.recovery_hops} recover${s.recovery_hops === 1 ? "y" : "ies"}` : "") +
    (d.terrain.kind === "height_field" ? "; terrain " + d.terrain.file : "; flat wall");
  legend(d);

  const view = $("view");
  const sc = new ReplayScene(view, d);
  const controls = new OrbitControls(sc.camera, sc.renderer.domElement);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;

  // Player state.
  let now = d.t0;
  let playing = false;
  let speed = 1;
  let follow = "formation";
  let frames = 0;  // drawn
  let dirty = true;  // something changed since the last drawing
  const hopsTotal = s.planned_hops;

  const slider = $("scrub");
  slider.min = String(Math.round(d.t0 * 1000));
  slider.max = String(Math.round(d.t1 * 1000));
  slider.step = "10";
  const speedSel = $("speed");
  for (const v of SPEEDS) speedSel.add(new Option(`${v}\u00d7`, String(v), v === 1, v === 1));
  const followSel = $("follow");
  followSel.add(new Option("formation", "formation", true, true));
  for (let k = 0; k < n; ++k) followSel.add(new Option(`robot ${k + 1}`, String(k)));
  followSel.add(new Option("free camera", "free"));

  // Event marks on the time line and the event list.
  const span = Math.max(d.t1 - d.t0, 1e-9);
  const markColours = { slip: PATH_COLOURS.fall, let_go: PATH_COLOURS.fall, end: "#ff1744",
    recovery: PATH_COLOURS.recovery, gripped: "#69f0ae" };
  $("marks").innerHTML = d.events.map((e) =>
    `<span style="left:${(100 * (e.t - d.t0)) / span}%;background:${markColours[e.kind] || "#fff"}" title="${escapeText(e.text)}"></span>`).join("");
  $("events").innerHTML = d.events.map((e, i) =>
    `<a data-i="${i}">${fmt(e.t)} s: ${escapeText(e.text)}</a>`).join("");
  $("events").addEventListener("click", (ev) => {
    const i = ev.target?.dataset?.i;
    if (i !== undefined) setTime(Math.max(d.t0, d.events[Number(i)].t - 1));
  });

  // The camera: a three-quarter view from out of the wall, a few metres off. Azimuth from the
  // wall's normal (+y) towards +x, elevation above the horizontal [deg], distance [m].
  function orbit(azimuth, elevation, distance) {
    const a = (azimuth * Math.PI) / 180;
    const e = (elevation * Math.PI) / 180;
    const c = controls.target;
    sc.camera.position.set(c.x + distance * Math.sin(a) * Math.cos(e),
      c.y + distance * Math.cos(a) * Math.cos(e), c.z + distance * Math.sin(e));
    controls.update();
  }
  sc.setTime(now);
  controls.target.copy(sc.followPoint("formation"));
  orbit(23, 11, 8.3);

  function setFollow(mode) {
    follow = mode === "formation" || mode === "free" ? mode : Number(mode);
    followSel.value = String(mode);
    dirty = true;
  }

  function update() {
    sc.setTime(now);
    if (follow !== "free") {
      const p = sc.followPoint(follow);
      const delta = p.clone().sub(controls.target);
      controls.target.add(delta);
      sc.camera.position.add(delta);
    }
    sc.aimSun(controls.target);
    controls.update();
    slider.value = String(Math.round(now * 1000));
    $("time").textContent = `${fmt(now)} s / ${fmt(d.t1)} s`;
    const lowest = Math.min(...sc.points.map((p) => p[2]));
    let hops = 0;
    for (const list of d.flights) {
      for (const f of list) if (f.kind === "hop" && f.t0 <= now) ++hops;
    }
    $("readout").innerHTML = `t <b>${fmt(now)} s</b> &nbsp; height <b>${fmt(lowest - sc.zStart, 2)} m</b>` +
      ` (centre ${fmt(sc.followPoint("formation").z - sc.zStart, 2)} m) &nbsp; hops <b>${hops}</b> of ${hopsTotal}`;
    let status = "";
    for (const e of d.events) if (e.t <= now + 1e-9 && now - e.t < 8) status = `${fmt(e.t)} s: ${e.text}`;
    if (!status && now >= d.t1 - 1e-9) status = s.succeeded ? "climb complete" : `climb failed: ${s.reason}`;
    $("status").textContent = status;
  }

  // Drawing happens on demand: when the time, the camera or the window changes, and every
  // animation frame while playing.
  function draw() {
    update();
    sc.render();
    ++frames;
    dirty = false;
  }

  function setTime(t) {
    now = Math.min(d.t1, Math.max(d.t0, t));
    draw();
  }

  function setPlaying(p) {
    playing = p;
    if (playing && now >= d.t1 - 1e-9) now = d.t0;
    $("play").textContent = playing ? "Pause" : "Play";
    dirty = true;
  }

  $("play").addEventListener("click", () => setPlaying(!playing));
  slider.addEventListener("input", () => {
    setTime(Number(slider.value) / 1000);
  });
  speedSel.addEventListener("change", () => {
    speed = Number(speedSel.value);
  });
  followSel.addEventListener("change", () => setFollow(followSel.value));
  window.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLSelectElement) return;
    if (e.code === "Space") {
      e.preventDefault();
      setPlaying(!playing);
    } else if (e.code === "ArrowRight") {
      setTime(now + 1);
    } else if (e.code === "ArrowLeft") {
      setTime(now - 1);
    }
  });

  function resize() {
    sc.resize(view.clientWidth, view.clientHeight);
    draw();
  }
  window.addEventListener("resize", resize);
  controls.addEventListener("change", () => {
    dirty = true;
  });
  resize();

  let last = performance.now();
  function frame(ts) {
    const dt = Math.max(0, Math.min(0.25, (ts - last) / 1000));
    last = ts;
    if (playing) {
      now += dt * speed;
      if (now >= d.t1) {
        now = d.t1;
        setPlaying(false);
      }
    }
    if (playing || dirty) draw();
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);

  const bg = BACKGROUND.match(/[0-9a-f]{2}/gi).map((h) => parseInt(h, 16));
  window.__cliffhopReplay = {
    ready: true,
    error: null,
    robots: n,
    t0: d.t0,
    t1: d.t1,
    background: bg,
    frames: () => frames,
    time: () => now,
    setTime,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    playing: () => playing,
    setFollow,
    orbit,
    robotWorld: (k) => sc.robots[k].position.toArray(),
    robotScreen: (k) => {
      const [x, y, z] = sc.screenOf(k);
      const r = sc.renderer.domElement.getBoundingClientRect();
      return [r.left + x, r.top + y, z];
    },
    tetherState: () => sc.tetherState,
    renderInfo: () => ({ ...sc.renderer.info.render }),
  };
}

try {
  main();
} catch (e) {
  console.error(e);
  const box = $("error");
  box.style.display = "flex";
  box.textContent = `The replay cannot be shown: ${e && e.message ? e.message : e}`;
  window.__cliffhopReplay = { ready: false, error: String(e && e.stack ? e.stack : e) };
}
