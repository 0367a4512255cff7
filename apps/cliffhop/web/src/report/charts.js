// Vega-Lite specifications of the report's charts, one builder per figure id, from the rows
// that `cliffhop reproduce` embedded (the same numbers as its CSVs; SI units, converted here for
// the axes where the paper uses others, e.g. micrometres).
import { CENTRE_COLOUR, robotColour } from "../palette.js";

/** The rows of a dataset embedded column by column ({columns, rows, values}) as objects. */
export function rowsOf(d) {
  const out = new Array(d.rows);
  for (let i = 0; i < d.rows; ++i) {
    const o = {};
    for (const c of d.columns) o[c] = d.values[c][i];
    out[i] = o;
  }
  return out;
}

// The colour scale of the nodes "robot 1", "robot 2", ... and "centre" in `rows`: robot k in its
// colour of the palette the replay uses too, on every chart.
function robotScale(rows, field = "node") {
  const names = new Set(rows.map((r) => r[field]));
  const robots = [...names].filter((n) => /^robot \d+$/.test(n))
    .sort((a, b) => Number(a.slice(6)) - Number(b.slice(6)));
  const domain = names.has("centre") ? [...robots, "centre"] : robots;
  return { domain,
    range: domain.map((n) => (n === "centre" ? CENTRE_COLOUR : robotColour(Number(n.slice(6)) - 1))) };
}

const base = (title, extra = {}) => ({
  $schema: "https://vega.github.io/schema/vega-lite/v6.json",
  title,
  width: 480,
  height: 260,
  config: { view: { stroke: "#d8dce2" }, axis: { grid: true, gridColor: "#eef0f2" } },
  ...extra,
});

function fig03(fig, d) {
  const ground = d.trajectory.filter((r) => r.hop === "ground");
  const wall = d.trajectory.filter((r) => r.hop === "wall");
  const line = {
    type: "line",
    point: false,
    strokeWidth: 2,
  };
  const colour = { field: "source", type: "nominal", title: null,
    scale: { domain: ["optimised", "6-DOF replay"], range: ["#b4530f", "#1f77b4"] } };
  return [
    base(`Level ground: ${fig.extra.ground.distance_m.toFixed(2)} m on ${(fig.extra.ground.propellant_kg * 1e3).toFixed(2)} g`, {
      data: { values: ground },
      mark: line,
      encoding: {
        x: { field: "x_m", type: "quantitative", title: "distance along the ground x [m]" },
        y: { field: "z_m", type: "quantitative", title: "height of the centre z [m]" },
        color: colour,
        strokeDash: { field: "source", type: "nominal", legend: null },
        order: { field: "t_s" },
      },
    }),
    base(`Up the wall: ${fig.extra.wall.rise_m} m in ${fig.extra.wall.flight_time_s.toFixed(3)} s`, {
      data: { values: wall },
      mark: line,
      encoding: {
        x: { field: "t_s", type: "quantitative", title: "time [s]" },
        y: { field: "z_m", type: "quantitative", title: "height up the wall z [m]" },
        color: colour,
        strokeDash: { field: "source", type: "nominal", legend: null },
        order: { field: "t_s" },
      },
    }),
  ];
}

function fig04(fig, d) {
  const rows = d.reach.filter((r) => r.rise_m !== null);
  return [
    base("Height of one 5 g hop (log scale)", {
      data: { values: rows },
      encoding: {
        x: { field: "body", type: "nominal", sort: { field: "surface_gravity_m_s2", order: "ascending" },
          title: null, axis: { labelAngle: 0 } },
        y: { field: "rise_m", type: "quantitative", scale: { type: "log" }, title: "rise [m]" },
      },
      // Points, not bars: the heights span metres to kilometres, and on a log scale a bar's
      // length would only say how far its base is below the value.
      layer: [
        { mark: { type: "point", shape: "circle", filled: true, size: 140, color: "#b4530f", opacity: 1 } },
        { mark: { type: "text", dy: -14 }, encoding: { text: { field: "rise_m", type: "quantitative", format: ".4~r" } } },
      ],
    }),
  ];
}

function eq02(fig, d) {
  return [
    base("theta_min = theta_load + acot(mu)", {
      layer: [
        {
          data: { values: d.theta_min },
          mark: { type: "line", strokeWidth: 2 },
          encoding: {
            x: { field: "friction", type: "quantitative", title: "friction coefficient mu", scale: { zero: false } },
            y: { field: "theta_min_deg", type: "quantitative", title: "theta_min [deg]", scale: { zero: false } },
            color: { field: "loading_angle_deg", type: "ordinal", title: "theta_load [deg]",
              scale: { scheme: "oranges" } },
          },
        },
        {
          data: { values: fig.extra.paper_points },
          mark: { type: "point", shape: "diamond", size: 120, filled: true, color: "#1f77b4" },
          encoding: {
            x: { field: "friction", type: "quantitative" },
            y: { field: "theta_min_deg", type: "quantitative" },
            tooltip: [{ field: "theta_min_deg", title: "paper [deg]" }],
          },
        },
      ],
    }),
  ];
}

function eq03(fig, d) {
  const rows = d.spine_load.map((r) => ({ ...r, ra_um: r.asperity_radius_m * 1e6, rs_um: `${(r.tip_radius_m * 1e6).toFixed(1)} um` }));
  const [lo, hi] = fig.extra.paper_band_n;
  return [
    base({ text: "Largest load of one spine (eq. 3) and what it holds",
      subtitle: "solid: f_max of eq. 3; dashed: the force held; shaded: the paper's 1-2 N" }, {
      layer: [
        {
          data: { values: [{ lo, hi }] },
          mark: { type: "rect", color: "#1f77b4", opacity: 0.12 },
          encoding: { y: { field: "lo", type: "quantitative" }, y2: { field: "hi" } },
        },
        {
          data: { values: rows },
          mark: { type: "line", strokeWidth: 2 },
          encoding: {
            x: { field: "ra_um", type: "quantitative", scale: { type: "log" }, title: "asperity radius r_a [um]" },
            y: { field: "f_max_n", type: "quantitative", scale: { type: "log" }, title: "load of one spine [N]" },
            color: { field: "rs_um", type: "nominal", title: "tip radius r_s" },
          },
        },
        {
          data: { values: rows },
          mark: { type: "line", strokeDash: [4, 3], strokeWidth: 1.5 },
          encoding: {
            x: { field: "ra_um", type: "quantitative" },
            y: { field: "holding_force_n", type: "quantitative" },
            color: { field: "rs_um", type: "nominal" },
          },
        },
      ],
    }),
  ];
}

function fig08(fig, d) {
  const h = fig.extra.cell_m * 1e6 / 2;
  const grid = d.surface.map((r) => ({ x0: r.x_m * 1e6 - h, x1: r.x_m * 1e6 + h, z0: r.z_m * 1e6 - h,
    z1: r.z_m * 1e6 + h, height_um: r.height_m * 1e6 }));
  const prof = d.profile.map((r) => ({ s_um: r.s_m * 1e6, height_um: r.height_m * 1e6 }));
  return [
    base("Height of the rock over a 256 um square", {
      width: 340,
      height: 340,
      data: { values: grid },
      mark: { type: "rect" },
      encoding: {
        x: { field: "x0", type: "quantitative", title: "along the wall [um]", scale: { domain: [0, 256], nice: false } },
        x2: { field: "x1" },
        y: { field: "z0", type: "quantitative", title: "up the wall [um]", scale: { domain: [0, 256], nice: false } },
        y2: { field: "z1" },
        color: { field: "height_um", type: "quantitative", title: "height [um]", scale: { scheme: "viridis" } },
      },
    }),
    base("A profile down the wall, where the spines are dragged", {
      width: 420,
      data: { values: prof },
      mark: { type: "line", strokeWidth: 1.2, color: "#444" },
      encoding: {
        x: { field: "s_um", type: "quantitative", title: "distance down the wall [um]" },
        y: { field: "height_um", type: "quantitative", title: "height [um]" },
      },
    }),
  ];
}

function fig09(fig, d) {
  const rows = [
    ...d.positions.map((r) => ({ ...r, kind: r.node === "hub" ? "hub" : "robot",
      label: r.node === "hub" ? "" : r.node.slice(6) })),
    ...d.tethers.map((r) => ({ ...r, kind: "tether", taut: r.tension_n > 1e-6 ? "taut" : "slack" })),
  ];
  return [
    {
      $schema: "https://vega.github.io/schema/vega-lite/v6.json",
      title: "Snapshots of the climb: robots (numbered), hub and tethers, seen on the wall",
      data: { values: rows },
      facet: { field: "snapshot", type: "nominal", sort: { field: "t_s", op: "min" },
        header: { title: null, labelFontSize: 12, labelLimit: 260 } },
      columns: 4,
      resolve: { scale: { x: "shared", y: "shared" } },
      spec: {
        width: 200,
        height: 230,
        layer: [
          {
            transform: [{ filter: "datum.kind === 'tether'" }],
            mark: { type: "rule", strokeWidth: 1.5 },
            encoding: {
              x: { field: "x1_m", type: "quantitative", title: "x along the wall [m]" },
              y: { field: "z1_m", type: "quantitative", title: "z up the wall [m]" },
              x2: { field: "x2_m" },
              y2: { field: "z2_m" },
              color: { field: "taut", type: "nominal", title: "tether",
                scale: { domain: ["slack", "taut"], range: ["#9aa3b2", "#e8590c"] } },
            },
          },
          {
            transform: [{ filter: "datum.kind === 'hub'" }],
            mark: { type: "square", size: 30, color: "#555", filled: true },
            encoding: { x: { field: "x_m", type: "quantitative" }, y: { field: "z_m", type: "quantitative" } },
          },
          {
            transform: [{ filter: "datum.kind === 'robot'" }],
            mark: { type: "circle", size: 260, opacity: 1 },
            encoding: {
              x: { field: "x_m", type: "quantitative" },
              y: { field: "z_m", type: "quantitative" },
              fill: { field: "node", type: "nominal", scale: robotScale(d.positions), legend: null },
              tooltip: [{ field: "node" }, { field: "t_s", format: ".2f" }, { field: "z_m", format: ".3f" }],
            },
          },
          {
            transform: [{ filter: "datum.kind === 'robot'" }],
            mark: { type: "text", color: "white", fontWeight: "bold", fontSize: 11 },
            encoding: { x: { field: "x_m", type: "quantitative" }, y: { field: "z_m", type: "quantitative" },
              text: { field: "label" } },
          },
        ],
      },
      config: { view: { stroke: "#d8dce2" }, axis: { grid: true, gridColor: "#eef0f2" } },
    },
  ];
}

function fig10(fig, d) {
  const enc = (axis, title) => ({
    x: { field: "t_s", type: "quantitative", title: "time [s]" },
    y: { field: axis, type: "quantitative", title },
    color: { field: "node", type: "nominal", title: null, scale: robotScale(d.positions) },
    strokeDash: { condition: { test: "datum.node === 'centre'", value: [5, 3] }, value: [1, 0] },
  });
  return [
    base("Height z of each robot and of the centre", { data: { values: d.positions }, mark: { type: "line", strokeWidth: 1.8 }, encoding: enc("z_m", "z up the wall [m]") }),
    base("Position x along the wall", { data: { values: d.positions }, mark: { type: "line", strokeWidth: 1.8 }, encoding: enc("x_m", "x along the wall [m]") }),
  ];
}

function fig11(fig, d) {
  return [
    {
      $schema: "https://vega.github.io/schema/vega-lite/v6.json",
      title: "Height z of each robot and of the centre; robot 1 fails its second grip",
      data: { values: d.heights },
      facet: { row: { field: "tethers", type: "nominal", header: { title: null, labelAngle: 0, labelAlign: "left", labelAnchor: "start", labelOrient: "top", labelFontSize: 12 } } },
      spec: {
        width: 900,
        height: 220,
        mark: { type: "line", strokeWidth: 1.8 },
        encoding: {
          x: { field: "t_s", type: "quantitative", title: "time [s]" },
          y: { field: "z_m", type: "quantitative", title: "z up the wall [m]" },
          color: { field: "node", type: "nominal", title: null, scale: robotScale(d.heights) },
          strokeDash: { condition: { test: "datum.node === 'centre'", value: [5, 3] }, value: [1, 0] },
        },
      },
      config: { view: { stroke: "#d8dce2" }, axis: { grid: true, gridColor: "#eef0f2" } },
    },
  ];
}

function monteCarlo(fig, d) {
  return [
    {
      $schema: "https://vega.github.io/schema/vega-lite/v6.json",
      title: `P(the formation falls), ${d.p_fail[0]?.failing === 2 ? "two robots" : "one robot"} failing to grip, with 95 % intervals`,
      data: { values: d.p_fail },
      facet: { column: { field: "model", type: "nominal", title: "load model", sort: ["shared", "tethered", "dynamic"] } },
      resolve: { scale: { x: "independent" } },
      spec: {
        width: d.p_fail.some((r) => r.model === "dynamic") ? 290 : 420,
        height: 260,
        encoding: {
          x: { field: "spines", type: "quantitative", title: "engaged spines per anchored robot" },
        },
        layer: [
          { mark: { type: "area", opacity: 0.18 },
            encoding: { y: { field: "ci_low", type: "quantitative" }, y2: { field: "ci_high" },
              fill: { field: "robots", type: "ordinal", scale: { scheme: "tableau10" }, legend: null } } },
          { mark: { type: "line", strokeWidth: 2, point: { size: 14 } },
            encoding: { y: { field: "p_fail", type: "quantitative", title: "probability of failure" },
              color: { field: "robots", type: "ordinal", title: "robots", scale: { scheme: "tableau10" } },
              tooltip: [{ field: "robots" }, { field: "spines" }, { field: "p_fail", format: ".4f" }] } },
        ],
      },
      config: { view: { stroke: "#d8dce2" }, axis: { grid: true, gridColor: "#eef0f2" } },
    },
  ];
}

// The trade study's normalised characteristics: the column of the dataset (figNN.csv) and its
// name on the charts.
const CHARACTERISTICS = {
  spines_norm: "spines per anchor S (eq. 10), normalised",
  distance_norm: "distance D (eq. 11), normalised",
  time_norm: "time T (eq. 12), normalised",
  area_norm: "area coverage A (eq. 13), normalised",
  links_norm: "links L (eq. 14), normalised",
};

function fitness(fig, d) {
  const best = fig.extra.best;
  const rows = d.fitness.map((r) => ({ ...r, best: r.robots === best ? "fittest" : "other" }));
  return [
    base("Overall fitness: product of the normalised characteristics", {
      data: { values: rows },
      encoding: {
        x: { field: "robots", type: "ordinal", title: "robots in the formation N", axis: { labelAngle: 0 } },
        y: { field: "fitness", type: "quantitative", title: "fitness" },
      },
      layer: [
        { mark: { type: "bar", width: { band: 0.6 } },
          encoding: { color: { field: "best", type: "nominal", title: null,
            scale: { domain: ["fittest", "other"], range: ["#b4530f", "#9aa3b2"] } } } },
        { mark: { type: "text", dy: -8 }, encoding: { text: { field: "fitness", type: "quantitative", format: ".3f" } } },
      ],
    }),
    base("The normalised characteristics (1 the fittest)", {
      width: 420,
      data: { values: d.fitness.flatMap((r) => Object.entries(CHARACTERISTICS)
        .map(([column, name]) => ({ robots: r.robots, characteristic: name, value: r[column] }))) },
      mark: { type: "line", point: true, strokeWidth: 1.8 },
      encoding: {
        x: { field: "robots", type: "ordinal", title: "robots in the formation N", axis: { labelAngle: 0 } },
        y: { field: "value", type: "quantitative", title: "normalised value" },
        color: { field: "characteristic", type: "nominal", title: null,
          scale: { domain: Object.values(CHARACTERISTICS) }, legend: { labelLimit: 260 } },
      },
    }),
    ...(d.capacity ? [capacityChart(fig, d)] : []),
  ];
}

// The fittest N over the capacities c of one spine that the study was rerun with.
function capacityChart(fig, d) {
  const c = fig.extra.capacity_n;
  const from = Math.min(...d.capacity.map((r) => r.capacity_from_n));
  const to = Math.max(...d.capacity.map((r) => r.capacity_to_n));
  return base({ text: "The fittest N against the capacity of one spine (eq. 10)",
    subtitle: `dashed: the scenario's c = ${c} N` }, {
    width: 420,
    height: 150,
    layer: [
      {
        data: { values: d.capacity },
        mark: { type: "rule", strokeWidth: 8, color: "#b4530f" },
        encoding: {
          x: { field: "capacity_from_n", type: "quantitative", title: "capacity of one spine c [N]",
            scale: { domain: [from, to], nice: false } },
          x2: { field: "capacity_to_n" },
          y: { field: "robots", type: "ordinal", title: "fittest N", sort: "descending" },
          tooltip: [{ field: "robots", title: "N" }, { field: "capacity_from_n", title: "from [N]", format: ".4f" },
            { field: "capacity_to_n", title: "to [N]", format: ".4f" }],
        },
      },
      {
        data: { values: [{ c }] },
        mark: { type: "rule", strokeDash: [4, 3], strokeWidth: 1.5, color: "#1f77b4" },
        encoding: { x: { field: "c", type: "quantitative" } },
      },
    ],
  });
}

function sec5(fig, d) {
  const bar = (field, title) => base(title, {
    width: 380,
    height: 170,
    data: { values: d.budget },
    encoding: {
      y: { field: "count", type: "nominal", title: null, sort: null, axis: { labelLimit: 260 } },
      x: { field, type: "quantitative", title },
    },
    layer: [
      { mark: { type: "bar", color: "#b4530f", height: { band: 0.6 } } },
      { mark: { type: "text", align: "left", dx: 4 }, encoding: { text: { field, type: "quantitative", format: ".4~r" } } },
    ],
  });
  return [bar("climb_m", "height climbed [m]"), bar("time_s", "time [s]")];
}

const BUILDERS = { fig03, fig04, eq02, eq03, fig08, fig09, fig10, fig11, fig12: monteCarlo,
  fig13: monteCarlo, fig14: fitness, fig15: fitness, sec5 };

/** The Vega-Lite specs of figure `fig` with its datasets `data` (name -> rows). */
export function chartsFor(fig, data) {
  const build = BUILDERS[fig.id];
  if (!build) throw new Error(`no charts for figure '${fig.id}'`);
  return build(fig, data);
}
