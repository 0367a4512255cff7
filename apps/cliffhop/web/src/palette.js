// The robots' colours, one list for every page cliffhop writes: robot k (1-based) is
// ROBOT_COLOURS[(k - 1) % ROBOT_COLOURS.length] in the replay's scene and legend and on the
// report's charts alike. Eight colours far apart in hue that read on the replay's dark
// background and on the report's white one.
export const ROBOT_COLOURS = ["#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4",
  "#f032e6", "#bfef45"];

/** The colour of robot k, counted from 0. */
export function robotColour(k) {
  return ROBOT_COLOURS[k % ROBOT_COLOURS.length];
}

/** The formation's centre on the report's charts (dark grey on white). */
export const CENTRE_COLOUR = "#444444";
