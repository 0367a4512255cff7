// The replay data of `cliffhop simulate --html` (apps/cliffhop/replay.hpp): decoding and
// lookups by time. No three.js here.

/** Values of a delta-encoded integer array, times `scale`. */
export function undelta(deltas, scale) {
  const out = new Float64Array(deltas.length);
  let v = 0;
  for (let i = 0; i < deltas.length; ++i) {
    v += deltas[i];
    out[i] = v * scale;
  }
  return out;
}

function track(t) {
  return { x: undelta(t.x_mm, 1e-3), y: undelta(t.y_mm, 1e-3), z: undelta(t.z_mm, 1e-3) };
}

/** The page's data, decoded. */
export function decode(raw) {
  if (raw.cliffhop_replay !== 1) throw new Error("not a cliffhop replay (cliffhop_replay != 1)");
  const times = undelta(raw.t_ms, 1e-3);
  if (times.length === 0) throw new Error("the replay has no samples");
  const robots = raw.robot_tracks.map(track);
  const hub = raw.hub_track ? track(raw.hub_track) : null;
  const flights = raw.robot_tracks.map(() => []);
  for (const f of raw.flights) flights[f.robot - 1]?.push(f);
  for (const list of flights) list.sort((a, b) => a.t0 - b.t0);
  return {
    raw,
    times,
    t0: times[0],
    t1: times[times.length - 1],
    robots,
    hub,
    flights,
    events: raw.events,
    radius: raw.robot_radius_m,
    tethers: raw.tethers,
    terrain: raw.terrain,
    summary: raw.summary,
  };
}

/** The sample interval holding time t: {i, f} with t = times[i] + f (times[i+1] - times[i]). */
export function locate(times, t) {
  const n = times.length;
  if (n === 1 || t <= times[0]) return { i: 0, f: 0 };
  if (t >= times[n - 1]) return { i: n - 2, f: 1 };
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  const span = times[hi] - times[lo];
  return { i: lo, f: span > 0 ? (t - times[lo]) / span : 0 };
}

/** Position of a track at a located time, into out [x, y, z]. */
export function positionAt(tr, at, out = [0, 0, 0]) {
  const { i, f } = at;
  const j = Math.min(i + 1, tr.x.length - 1);
  out[0] = tr.x[i] + f * (tr.x[j] - tr.x[i]);
  out[1] = tr.y[i] + f * (tr.y[j] - tr.y[i]);
  out[2] = tr.z[i] + f * (tr.z[j] - tr.z[i]);
  return out;
}

/** The flight of a robot under way at time t, or null. */
export function flightAt(list, t) {
  let lo = 0;
  let hi = list.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (list[mid].t0 <= t) lo = mid + 1;
    else hi = mid;
  }
  const f = lo > 0 ? list[lo - 1] : null;
  return f && t < f.t1 ? f : null;
}

/** The planned thrust [N] of flight f at time t (linear between nodes), or null. */
export function thrustAt(f, t) {
  if (!f || !f.thrust || f.thrust.length === 0) return null;
  const tau = t - f.t0;
  const nodes = f.thrust;
  if (tau <= nodes[0][0]) return nodes[0].slice(1);
  for (let k = 1; k < nodes.length; ++k) {
    const a = nodes[k - 1];
    const b = nodes[k];
    if (tau <= b[0]) {
      const span = b[0] - a[0];
      const u = span > 0 ? (tau - a[0]) / span : 1;
      return [a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]), a[3] + u * (b[3] - a[3])];
    }
  }
  return nodes[nodes.length - 1].slice(1);
}

/**
 * Every robot's path as segments between consecutive samples where it moved, sorted by their
 * end time, each of a kind: "hop" (a planned flight), "recovery" or "fall" (any other motion:
 * hanging after a slip, an anchor that let go).
 */
export function pathSegments(d, r, minStep = 5e-4) {
  const tr = d.robots[r];
  const list = d.flights[r];
  const segs = [];
  let k = 0;
  for (let i = 1; i < d.times.length; ++i) {
    const dx = tr.x[i] - tr.x[i - 1];
    const dy = tr.y[i] - tr.y[i - 1];
    const dz = tr.z[i] - tr.z[i - 1];
    if (dx * dx + dy * dy + dz * dz < minStep * minStep) continue;
    const tm = 0.5 * (d.times[i - 1] + d.times[i]);
    while (k < list.length && list[k].t1 < tm) ++k;
    const f = k < list.length && list[k].t0 <= tm ? list[k] : null;
    segs.push({ i, t: d.times[i], kind: f ? f.kind : "fall" });
  }
  return segs;
}
