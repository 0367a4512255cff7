// The three.js scene of a replay: the cliff, the robots, their thrust, the tethers and hub, and
// the paths flown. Frame W of the wall throughout (x along the wall, y out of it, z up): the
// camera's up is +z.
import * as THREE from "three";
import { locate, positionAt, flightAt, thrustAt, pathSegments } from "./data.js";
import { robotColour } from "../palette.js";

export const PATH_COLOURS = { recovery: "#ffe066", fall: "#ff5252" };
export const TETHER_SLACK = "#9fb3cf";
export const TETHER_TAUT = ["#ffd54f", "#ff3d00"];
export const BACKGROUND = "#1d2533";

// A small deterministic PRNG (mulberry32), so that the rock looks the same every time.
function prng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// One metre of rock: speckled grey-brown, its edge a faint line (a 1 m grid on the wall).
function rockTexture() {
  const n = 256;
  const c = document.createElement("canvas");
  c.width = n;
  c.height = n;
  const g = c.getContext("2d");
  g.fillStyle = "#8c7b69";
  g.fillRect(0, 0, n, n);
  const rnd = prng(7);
  for (let k = 0; k < 2600; ++k) {
    const v = Math.floor(90 + 90 * rnd());
    g.fillStyle = `rgba(${v + 20},${v + 8},${v - 8},${0.25 + 0.35 * rnd()})`;
    const s = 1 + 5 * rnd() * rnd();
    g.fillRect(rnd() * n, rnd() * n, s, s);
  }
  g.strokeStyle = "rgba(40,32,26,0.55)";
  g.lineWidth = 3;
  g.strokeRect(0, 0, n, n);
  const t = new THREE.CanvasTexture(c);
  t.wrapS = THREE.RepeatWrapping;
  t.wrapT = THREE.RepeatWrapping;
  t.colorSpace = THREE.SRGBColorSpace;
  t.anisotropy = 4;
  return t;
}

function textCanvas(text, colour) {
  const c = document.createElement("canvas");
  const g = c.getContext("2d");
  const font = "bold 44px system-ui, 'DejaVu Sans', sans-serif";
  g.font = font;
  c.width = Math.ceil(g.measureText(text).width) + 16;
  c.height = 60;
  g.font = font;
  g.fillStyle = colour;
  g.textBaseline = "middle";
  g.shadowColor = "rgba(0,0,0,0.8)";
  g.shadowBlur = 6;
  g.fillText(text, 8, 31);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  return { tex, aspect: c.width / c.height };
}

// Text facing the camera, \p height [m] tall.
function textSprite(text, colour, height) {
  const { tex, aspect } = textCanvas(text, colour);
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthWrite: false }));
  s.scale.set(height * aspect, height, 1);
  return s;
}

// Text painted on the wall (in the plane y = const, read from +y: left to right is -x),
// \p height [m] tall; returns the mesh and its width [m].
function wallText(text, colour, height) {
  const { tex, aspect } = textCanvas(text, colour);
  const g = new THREE.PlaneGeometry(height * aspect, height);
  g.rotateX(Math.PI / 2);
  g.rotateZ(Math.PI);
  const m = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ map: tex, transparent: true, depthWrite: false }));
  return { mesh: m, width: height * aspect };
}

// The surface y = h(x, z) over a grid: vertices (x0 + i dx, h, z0 + k dz), each cell split
// along its (i, k)-(i+1, k+1) diagonal as the C++ height field is; uv in metres.
function surfaceGeometry(x0, z0, dx, dz, nx, nz, h) {
  const pos = new Float32Array(nx * nz * 3);
  const uv = new Float32Array(nx * nz * 2);
  for (let k = 0; k < nz; ++k) {
    for (let i = 0; i < nx; ++i) {
      const v = k * nx + i;
      const x = x0 + i * dx;
      const z = z0 + k * dz;
      pos[3 * v] = x;
      pos[3 * v + 1] = h(i, k);
      pos[3 * v + 2] = z;
      uv[2 * v] = x;
      uv[2 * v + 1] = z;
    }
  }
  const index = [];
  for (let k = 0; k + 1 < nz; ++k) {
    for (let i = 0; i + 1 < nx; ++i) {
      const a = k * nx + i;
      const b = a + 1;
      const c = a + nx;
      const d = c + 1;
      // Counter-clockwise seen from +y (out of the wall).
      index.push(a, d, b, a, c, d);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(pos, 3));
  g.setAttribute("uv", new THREE.BufferAttribute(uv, 2));
  g.setIndex(index);
  g.computeVertexNormals();
  return g;
}

// The cliff and a function giving its surface height y at (x, z).
function buildCliff(terrain) {
  let geometry;
  let heightAt;
  let box;
  if (terrain.kind === "height_field") {
    const { x0, z0, spacing, nx, nz } = terrain;
    const h = new Float32Array(terrain.h_mm.length);
    let v = 0;
    for (let i = 0; i < h.length; ++i) {
      v += terrain.h_mm[i];
      h[i] = v * 1e-3;
    }
    geometry = surfaceGeometry(x0, z0, spacing, spacing, nx, nz, (i, k) => h[k * nx + i]);
    heightAt = (x, z) => {
      const i = Math.min(nx - 1, Math.max(0, Math.round((x - x0) / spacing)));
      const k = Math.min(nz - 1, Math.max(0, Math.round((z - z0) / spacing)));
      return h[k * nx + i];
    };
    box = { x0, x1: x0 + (nx - 1) * spacing, z0, z1: z0 + (nz - 1) * spacing };
  } else {
    const { x_min, x_max, z_min, z_max } = terrain;
    geometry = surfaceGeometry(x_min, z_min, x_max - x_min, z_max - z_min, 2, 2, () => 0);
    heightAt = () => 0;
    box = { x0: x_min, x1: x_max, z0: z_min, z1: z_max };
  }
  const material = new THREE.MeshStandardMaterial({ map: rockTexture(), roughness: 0.95,
    metalness: 0.0, side: THREE.DoubleSide });
  const mesh = new THREE.Mesh(geometry, material);
  mesh.receiveShadow = true;
  return { mesh, heightAt, box };
}

export class ReplayScene {
  constructor(container, d) {
    this.d = d;
    const n = d.robots.length;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(BACKGROUND);
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    container.appendChild(this.renderer.domElement);

    const scene = new THREE.Scene();
    this.scene = scene;
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.05, 5000);
    this.camera.up.set(0, 0, 1);

    scene.add(new THREE.HemisphereLight("#dfe8ff", "#5a4a3a", 1.1));
    this.sun = new THREE.DirectionalLight("#fff2dc", 2.4);
    this.sun.castShadow = true;
    this.sun.shadow.mapSize.set(1024, 1024);
    const sc = this.sun.shadow.camera;
    sc.left = -6;
    sc.right = 6;
    sc.top = 6;
    sc.bottom = -6;
    sc.near = 0.5;
    sc.far = 40;
    scene.add(this.sun, this.sun.target);

    // The cliff, a line and a label every few metres of height above the start.
    const cliff = buildCliff(d.terrain);
    this.cliff = cliff;
    scene.add(cliff.mesh);
    const zStart = Math.min(...d.raw.start_m.map((p) => p[2]));
    this.zStart = zStart;
    const span = cliff.box.z1 - cliff.box.z0;
    const step = span < 25 ? 1 : span < 120 ? 5 : 10;
    const lineVerts = [];
    for (let z = zStart + step * Math.ceil((cliff.box.z0 - zStart) / step); z <= cliff.box.z1; z += step) {
      const nSeg = 40;
      for (let s = 0; s < nSeg; ++s) {
        for (const u of [s / nSeg, (s + 1) / nSeg]) {
          const x = cliff.box.x0 + u * (cliff.box.x1 - cliff.box.x0);
          lineVerts.push(x, cliff.heightAt(x, z) + 0.01, z);
        }
      }
      const { mesh, width } = wallText(`${Math.round(z - zStart)} m`, "#f4f1ea", 0.24);
      const lx = cliff.box.x0 + 0.3 + width / 2;
      let top = -Infinity;  // above the rock under all of the label
      for (let u = -0.5; u <= 0.5; u += 0.125) {
        for (const v of [0, 0.14, 0.28]) top = Math.max(top, cliff.heightAt(lx + u * width, z + v));
      }
      mesh.position.set(lx, top + 0.01, z + 0.15);
      scene.add(mesh);
    }
    const lineGeom = new THREE.BufferGeometry();
    lineGeom.setAttribute("position", new THREE.Float32BufferAttribute(lineVerts, 3));
    scene.add(new THREE.LineSegments(lineGeom, new THREE.LineBasicMaterial({ color: "#2e2620",
      transparent: true, opacity: 0.7 })));

    // Robots, their numbers and their thrust.
    const r = d.radius;
    const sphere = new THREE.SphereGeometry(r, 32, 16);
    const cone = new THREE.ConeGeometry(0.35 * r, 1, 16, 1, true);
    this.robots = [];
    this.plumes = [];
    this.labels = [];
    for (let k = 0; k < n; ++k) {
      const m = new THREE.Mesh(sphere, new THREE.MeshStandardMaterial({
        color: robotColour(k), roughness: 0.45, metalness: 0.15 }));
      m.castShadow = true;
      scene.add(m);
      this.robots.push(m);
      const p = new THREE.Mesh(cone, new THREE.MeshBasicMaterial({ color: "#ffb347",
        transparent: true, opacity: 0.85, depthWrite: false }));
      p.visible = false;
      scene.add(p);
      this.plumes.push(p);
      const l = textSprite(String(k + 1), "#ffffff", 0.16);
      scene.add(l);
      this.labels.push(l);
    }
    this.thrustMax = 1e-9;
    for (const list of d.flights) {
      for (const f of list) {
        for (const q of f.thrust || []) this.thrustMax = Math.max(this.thrustMax, Math.hypot(q[1], q[2], q[3]));
      }
    }

    // Tethers (thin cylinders, coloured by how taut) and the hub.
    this.edges = d.tethers.edges;
    const rod = new THREE.CylinderGeometry(0.012, 0.012, 1, 8, 1, true);
    this.tethers = this.edges.map(() => {
      const t = new THREE.Mesh(rod, new THREE.MeshStandardMaterial({ color: TETHER_SLACK, roughness: 0.6 }));
      t.castShadow = true;
      scene.add(t);
      return t;
    });
    this.hub = null;
    if (d.hub) {
      this.hub = new THREE.Mesh(new THREE.SphereGeometry(0.05, 16, 8),
        new THREE.MeshStandardMaterial({ color: "#d0d4da", roughness: 0.4, metalness: 0.5 }));
      this.hub.castShadow = true;
      scene.add(this.hub);
    }

    // Paths flown: per robot, segments sorted by the time they end, drawn up to now.
    this.paths = [];
    for (let k = 0; k < n; ++k) {
      const segs = pathSegments(d, k);
      const pos = new Float32Array(segs.length * 6);
      const col = new Float32Array(segs.length * 6);
      const times = new Float64Array(segs.length);
      const tr = d.robots[k];
      const own = new THREE.Color(robotColour(k)).lerp(new THREE.Color("#ffffff"), 0.35);
      const colours = { hop: own, recovery: new THREE.Color(PATH_COLOURS.recovery),
        fall: new THREE.Color(PATH_COLOURS.fall) };
      segs.forEach((s, j) => {
        const a = s.i - 1;
        const b = s.i;
        pos.set([tr.x[a], tr.y[a], tr.z[a], tr.x[b], tr.y[b], tr.z[b]], 6 * j);
        const c = colours[s.kind];
        col.set([c.r, c.g, c.b, c.r, c.g, c.b], 6 * j);
        times[j] = s.t;
      });
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.BufferAttribute(pos, 3));
      g.setAttribute("color", new THREE.BufferAttribute(col, 3));
      const line = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true,
        transparent: true, opacity: 0.8 }));
      line.frustumCulled = false;
      scene.add(line);
      this.paths.push({ line, times });
    }

    this.tmp = [0, 0, 0];
    this.now = d.t0;
    this.at = locate(d.times, d.t0);
  }

  /** Put everything where it is at time t. */
  setTime(t) {
    const d = this.d;
    this.now = t;
    const at = locate(d.times, t);
    this.at = at;
    const r = d.radius;
    const pts = [];
    d.robots.forEach((tr, k) => {
      const p = positionAt(tr, at, [0, 0, 0]);
      pts.push(p);
      this.robots[k].position.set(p[0], p[1], p[2]);
      this.labels[k].position.set(p[0], p[1] + r * 0.2, p[2] + r + 0.12);
      const f = flightAt(d.flights[k], t);
      const th = thrustAt(f, t);
      const plume = this.plumes[k];
      const mag = th ? Math.hypot(th[0], th[1], th[2]) : 0;
      if (mag > 1e-6) {
        const dir = new THREE.Vector3(-th[0] / mag, -th[1] / mag, -th[2] / mag);
        const len = 0.15 + 0.45 * (mag / this.thrustMax);
        plume.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir);
        plume.scale.set(1, len, 1);
        plume.position.set(p[0] + dir.x * (r + len / 2), p[1] + dir.y * (r + len / 2), p[2] + dir.z * (r + len / 2));
        plume.visible = true;
      } else {
        plume.visible = false;
      }
    });
    const hub = d.hub ? positionAt(d.hub, at, [0, 0, 0]) : null;
    if (this.hub && hub) this.hub.position.set(hub[0], hub[1], hub[2]);
    const { rest_length_m: l0, max_length_m: lmax } = d.tethers;
    const slack = new THREE.Color(TETHER_SLACK);
    const taut0 = new THREE.Color(TETHER_TAUT[0]);
    const taut1 = new THREE.Color(TETHER_TAUT[1]);
    this.tetherState = this.edges.map(([a, b], e) => {
      const pa = a === 0 ? hub : pts[a - 1];
      const pb = b === 0 ? hub : pts[b - 1];
      const m = this.tethers[e];
      if (!pa || !pb) {
        m.visible = false;
        return null;
      }
      const A = new THREE.Vector3(...pa);
      const B = new THREE.Vector3(...pb);
      const len = A.distanceTo(B);
      m.visible = len > 1e-6;
      m.position.copy(A).add(B).multiplyScalar(0.5);
      m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), B.clone().sub(A).normalize());
      m.scale.set(1, len, 1);
      const strain = (len - l0) / Math.max(lmax - l0, 1e-9);
      if (strain <= 0) m.material.color.copy(slack);
      else m.material.color.copy(taut0).lerp(taut1, Math.min(1, strain));
      return { length: len, taut: strain > 0 };
    });
    for (const { line, times } of this.paths) {
      let lo = 0;
      let hi = times.length;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (times[mid] <= t + 1e-9) lo = mid + 1;
        else hi = mid;
      }
      line.geometry.setDrawRange(0, 2 * lo);
    }
    this.points = pts;
  }

  /** The point the camera follows: "formation" (the robots' centre) or a robot index. */
  followPoint(mode) {
    const pts = this.points;
    if (typeof mode === "number") return new THREE.Vector3(...pts[mode]);
    const c = new THREE.Vector3();
    for (const p of pts) c.add(new THREE.Vector3(...p));
    return c.multiplyScalar(1 / pts.length);
  }

  /** Keep the sun's shadow around \p target. */
  aimSun(target) {
    this.sun.target.position.copy(target);
    this.sun.position.copy(target).add(new THREE.Vector3(-4, 10, 8));
  }

  resize(w, h) {
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = `${w}px`;
    this.renderer.domElement.style.height = `${h}px`;
    this.camera.aspect = w / Math.max(h, 1);
    this.camera.updateProjectionMatrix();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  /** Robot k's centre on the canvas, in CSS pixels from the canvas's top left. */
  screenOf(k) {
    const v = this.robots[k].position.clone().project(this.camera);
    const el = this.renderer.domElement;
    return [((v.x + 1) / 2) * el.clientWidth, ((1 - v.y) / 2) * el.clientHeight, v.z];
  }
}
