"""The network map's outputs (docs/interface.md "map"): GeoJSON, CSV, a self-contained HTML
page and a PNG, all drawn from the sites and the routes' centre lines alone."""

from __future__ import annotations

import csv
import html
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

from rail_adhesion.network.geopackage import iso_utc
from rail_adhesion.network.sites import Site

PROPERTIES = ("site_id", "condition", "confidence", "runs_seen", "runs_passed", "first_seen",
              "last_seen", "start_chainage_m", "end_chainage_m")
#: line colour per condition (the page and the PNG use the same)
COLOURS = {"low": "#f28e2b", "very_low": "#d62728", "normal": "#4e79a7", "wet": "#59a14f",
           "dry": "#9c9c9c", "unknown": "#7f7f7f"}
_DIGITS = 7  # 1e-7 deg ≈ 1 cm: beyond the positioning error (RFC 7946 section 11.2)


def properties(site: Site) -> dict:
    return {"site_id": site.site_id, "condition": site.condition,
            "confidence": round(site.confidence, 4), "runs_seen": site.runs_seen,
            "runs_passed": site.runs_passed, "first_seen": iso_utc(site.first_seen_ns),
            "last_seen": iso_utc(site.last_seen_ns),
            "start_chainage_m": round(site.start_chainage_m, 2),
            "end_chainage_m": round(site.end_chainage_m, 2), "route_id": site.route_id}


def feature_collection(sites: Sequence[Site]) -> dict:
    """RFC 7946 FeatureCollection: a LineString per site, [longitude, latitude] in WGS 84
    (no "crs" member); a site without coordinates has a null geometry (RFC 7946 section 3.2)."""
    features = []
    for s in sites:
        coords = [[round(lon, _DIGITS), round(lat, _DIGITS)] for lon, lat in s.coordinates]
        geometry = {"type": "LineString", "coordinates": coords} if len(coords) >= 2 else None
        features.append({"type": "Feature", "id": s.site_id, "geometry": geometry,
                         "properties": properties(s)})
    return {"type": "FeatureCollection", "features": features}


def write_geojson(sites: Sequence[Site], path: Path) -> None:
    path.write_text(json.dumps(feature_collection(sites), indent=1, allow_nan=False) + "\n")


def write_csv(sites: Sequence[Site], path: Path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=[*PROPERTIES, "route_id"], lineterminator="\n")
        w.writeheader()
        for s in sites:
            w.writerow(properties(s))


_PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy"
 content="default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'">
<title>Low-adhesion sites</title>
<style>
body {{ font: 14px sans-serif; margin: 1em; }}
svg {{ border: 1px solid #ccc; background: #fbfbf8; }}
table {{ border-collapse: collapse; margin-top: 1em; }}
td, th {{ border: 1px solid #ccc; padding: 2px 6px; text-align: right; }}
tr.hi {{ background: #ffe9a8; }}
.legend span {{ display: inline-block; width: 2em; height: 0.6em; margin: 0 0.3em 0 1em; }}
</style></head>
<body>
<h1>Low-adhesion sites</h1>
<p>{summary}</p>
<div class="legend">{legend} &nbsp; line opacity: confidence; grey: the routes</div>
<svg id="map" width="900" height="560" viewBox="0 0 900 560"></svg>
<table id="sites"><thead><tr>{head}</tr></thead><tbody></tbody></table>
<script type="application/json" id="data">{data}</script>
<script>
"use strict";
const data = JSON.parse(document.getElementById("data").textContent);
const colours = data.colours, svg = document.getElementById("map"), NS = svg.namespaceURI;
const lines = data.routes.concat(data.sites.features.filter(f => f.geometry)
  .map(f => f.geometry.coordinates));
const pts = lines.flat();
const lat0 = pts.length ? pts.reduce((a, p) => a + p[1], 0) / pts.length : 0;
const kx = Math.cos(lat0 * Math.PI / 180);
const xs = pts.map(p => p[0] * kx), ys = pts.map(p => p[1]);
const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
const W = 900, H = 560, pad = 30;
const scale = Math.min((W - 2 * pad) / Math.max(x1 - x0, 1e-9),
                       (H - 2 * pad) / Math.max(y1 - y0, 1e-9));
const xy = p => [pad + (p[0] * kx - x0) * scale, H - pad - (p[1] - y0) * scale];
function polyline(coords, attrs) {{
  const el = document.createElementNS(NS, "polyline");
  el.setAttribute("points", coords.map(p => xy(p).map(v => v.toFixed(1)).join(",")).join(" "));
  el.setAttribute("fill", "none");
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  svg.appendChild(el);
  return el;
}}
for (const r of data.routes) polyline(r, {{stroke: "#999", "stroke-width": 3}});
const body = document.querySelector("#sites tbody");
let drawn = 0;
for (const f of data.sites.features) {{
  const p = f.properties, row = body.insertRow();
  row.dataset.siteId = p.site_id;
  for (const k of data.columns) row.insertCell().textContent =
    typeof p[k] === "number" && !Number.isInteger(p[k])
      ? p[k].toFixed(k === "confidence" ? 2 : 1) : p[k];
  if (!f.geometry) continue;
  const el = polyline(f.geometry.coordinates, {{stroke: colours[p.condition] || "#000",
    "stroke-width": 9, "stroke-opacity": (0.3 + 0.7 * p.confidence).toFixed(2),
    "stroke-linecap": "round", "data-site-id": p.site_id}});
  const title = document.createElementNS(NS, "title");
  title.textContent = p.site_id + ": " + p.condition + ", confidence " + p.confidence.toFixed(2)
    + ", seen by " + p.runs_seen + " runs, passed by " + p.runs_passed;
  el.appendChild(title);
  el.addEventListener("mouseenter", () => row.classList.add("hi"));
  el.addEventListener("mouseleave", () => row.classList.remove("hi"));
  drawn += 1;
}}
document.body.dataset.sitesDrawn = String(drawn);
</script>
</body></html>
"""


def write_html(sites: Sequence[Site], routes: Mapping[str, Sequence[tuple[float, float]]],
               path: Path, summary: str) -> None:
    """One page, no network access: the data inline, drawn by inline script into an SVG."""
    data = {"sites": feature_collection(sites), "colours": COLOURS, "columns": list(PROPERTIES),
            "routes": [[[round(lon, _DIGITS), round(lat, _DIGITS)] for lon, lat in line]
                       for line in routes.values() if len(line) >= 2]}
    text = json.dumps(data, allow_nan=False).replace("</", "<\\/")
    legend = "".join(f'<span style="background:{COLOURS[c]}"></span>{c}'
                     for c in ("low", "very_low"))
    head = "".join(f"<th>{html.escape(k)}</th>" for k in PROPERTIES)
    path.write_text(_PAGE.format(summary=html.escape(summary), legend=legend, head=head,
                                 data=text))


def write_png(sites: Sequence[Site], routes: Mapping[str, Sequence[tuple[float, float]]],
              path: Path, title: str) -> None:
    """The map for reports: routes in grey, sites coloured by condition, alpha by confidence."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5), dpi=100)
    lats = [lat for line in routes.values() for _lon, lat in line]
    lat0 = sum(lats) / len(lats) if lats else 0.0
    for line in routes.values():
        if len(line) >= 2:
            ax.plot([p[0] for p in line], [p[1] for p in line], color="#999", lw=3, zorder=1)
    for s in sites:
        if len(s.coordinates) < 2:
            continue
        ax.plot([p[0] for p in s.coordinates], [p[1] for p in s.coordinates],
                color=COLOURS.get(s.condition, "#000"), lw=7, solid_capstyle="round",
                alpha=0.3 + 0.7 * s.confidence, zorder=2)
        lon, lat = s.coordinates[len(s.coordinates) // 2]
        ax.annotate(f"{s.site_id}\n{s.runs_seen}/{s.runs_seen + s.runs_passed} runs",
                    (lon, lat), textcoords="offset points", xytext=(6, 6), fontsize=7)
    for c in ("low", "very_low"):
        ax.plot([], [], color=COLOURS[c], lw=7, label=c)
    ax.legend(loc="best", fontsize=8)
    ax.set_aspect(1.0 / max(math.cos(math.radians(lat0)), 1e-6))
    ax.set_xlabel("longitude [deg]")
    ax.set_ylabel("latitude [deg]")
    ax.set_title(title, fontsize=10)
    ax.ticklabel_format(useOffset=False)
    fig.tight_layout()
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
