// Numbers and units for people: the column names carry SI units (docs/cli.md), the page shows
// them with a few significant digits and their unit written out.

const UNIT_SUFFIXES = [
  ["_m_per_s", "m/s"],
  ["_deg_per_s", "deg/s"],
  ["_kg_per_m3", "kg/m³"],
  ["_per_s", "1/s"],
  ["_deg", "deg"],
  ["_kg", "kg"],
  ["_Pa", "Pa"],
  ["_J", "J"],
  ["_N", "N"],
  ["_m", "m"],
  ["_g", "g"],
  ["_s", "s"],
];

/** The unit of a column from its name's suffix ("" when dimensionless). */
export function unitOf(column) {
  for (const [suffix, unit] of UNIT_SUFFIXES) {
    if (column.endsWith(suffix)) return unit;
  }
  return "";
}

/** A number with `digits` significant digits and thousands kept readable; "–" when absent. */
export function num(v, digits = 4) {
  if (v === null || v === undefined || !Number.isFinite(v)) return "–";
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e6 || a < 1e-3)) return v.toExponential(digits - 1);
  return Number(v.toPrecision(digits)).toLocaleString("en-US", { maximumFractionDigits: 6 });
}

/** Value and unit, e.g. "1.29e+6 N". */
export function withUnit(v, unit, digits = 4) {
  const s = num(v, digits);
  return s === "–" || !unit ? s : `${s} ${unit}`;
}

/** An element with attributes and children (strings become text nodes). */
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children.flat()) {
    if (c !== null && c !== undefined) e.append(c instanceof Node ? c : String(c));
  }
  return e;
}
