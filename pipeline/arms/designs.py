"""Designed-arm cards: the chosen design of a codesign case or a study's optimum, drawn.

For every chosen design (config ``report.designs``; rule ``design_card`` in
pipeline/rules/designs.smk) three pictures of one arm among its targets:

- a drawing of the chosen arm over the arm file's design (the initial one) at the same
  posture, among the design's targets (:func:`plot_design`);
- a key-frame strip of the FMU-co-simulated motion (:func:`plot_keyframes`), for the PDF;
- an interactive 3-D view of the same motion (:func:`viewer_html`): one self-contained HTML
  page (a canvas and plain JavaScript, no download, works offline) that turns with the mouse
  and plays the motion, for the HTML report.

Lengths in metres; the arm's links are the origins of its DH frames (base, joints, tool).
"""
from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from casadi_models import kinematics
from pipeline.core.plotting import FAIL, plt, save

CHOSEN = "#0072b2"   # the chosen design (Okabe-Ito blue)
INITIAL = "#999999"  # the arm file's design
TARGETS = "#e69f00"  # targets (Okabe-Ito orange)
MAX_FRAMES = 240     # frames of the 3-D view (the motion resampled evenly in time)


def link_points(arm: str, design: Sequence[float], Q: np.ndarray) -> np.ndarray:
    """Origins of the base, joint and tool frames: (K, n + 2, 3) for postures Q (K, n)."""
    kin = kinematics(arm)
    F = kin.frames(np.atleast_2d(np.asarray(Q, dtype=float)), np.asarray(design, dtype=float))
    return np.asarray(F)[..., :3, 3]


def read_motion(simulated: str | Path, n_joints: int, trajectory: str | None = None) -> dict[str, Any]:
    """One co-simulated trajectory of an FMU check's ``simulated.csv``: name, t (K,), q (K, n)
    (the first trajectory when ``trajectory`` is None)."""
    df = pd.read_csv(simulated)
    if df.empty:
        raise ValueError(f"{simulated}: no simulated trajectory")
    name = trajectory or str(df["trajectory"].iloc[0])
    d = df[df["trajectory"] == name]
    if d.empty:
        raise ValueError(f"{simulated}: no trajectory {name!r} (has {sorted(df['trajectory'].unique())})")
    q = d[[f"q{i + 1}" for i in range(n_joints)]].to_numpy(float)
    return {"name": name, "t": d["t"].to_numpy(float), "q": q}


def resample(t: np.ndarray, q: np.ndarray, n: int = MAX_FRAMES) -> tuple[np.ndarray, np.ndarray]:
    """The motion at ``n`` evenly spaced times (or as it is when shorter)."""
    if len(t) <= n:
        return t, q
    tt = np.linspace(t[0], t[-1], n)
    return tt, np.column_stack([np.interp(tt, t, q[:, i]) for i in range(q.shape[1])])


def _box(ax, pts: np.ndarray, pad: float = 0.08, zoom: float = 1.0) -> None:
    """Equal scaling around the arm and its targets (never a sliver of a large box)."""
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, max(float((hi - lo).max()) / 2 * (1 + pad), 1e-3)
    ax.set_xlim(c[0] - r, c[0] + r), ax.set_ylim(c[1] - r, c[1] + r), ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1), zoom=zoom)


def _chain(ax, P: np.ndarray, colour: str, label: str, lw: float = 2.5, ls: str = "-") -> None:
    ax.plot(P[:, 0], P[:, 1], P[:, 2], ls, color=colour, lw=lw, label=label)
    ax.scatter(P[:-1, 0], P[:-1, 1], P[:-1, 2], color=colour, s=12, depthshade=False)
    ax.scatter(*P[-1], color=colour, marker="D", s=22, depthshade=False)


def plot_design(arm: str, chosen: Sequence[float], initial: Sequence[float], q: np.ndarray,
                targets: np.ndarray, title: str, out: str | Path, posture: str = "") -> None:
    """The chosen arm over the arm file's design at posture ``q``, among ``targets`` (N, 3)."""
    Pc, Pi = link_points(arm, chosen, q)[0], link_points(arm, initial, q)[0]
    fig = plt.figure(figsize=(5.2, 4.6))
    ax = fig.add_subplot(projection="3d")
    if len(targets):
        ax.scatter(*np.asarray(targets).T, s=6, color=TARGETS, alpha=0.7, depthshade=False,
                   label=f"targets ({len(targets)})")
    _chain(ax, Pi, INITIAL, "arm file's design", lw=2.0, ls="--")
    _chain(ax, Pc, CHOSEN, "chosen design")
    _box(ax, np.vstack([Pc, Pi] + ([np.asarray(targets)] if len(targets) else [])))
    ax.set_xlabel("x [m]", labelpad=2), ax.set_ylabel("y [m]", labelpad=2), ax.set_zlabel("z [m]", labelpad=2)
    ax.tick_params(labelsize=7, pad=0)
    ax.set_title(title + (f"\n{posture}" if posture else ""), fontsize=9)
    fig.legend(loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.subplots_adjust(left=0.0, right=0.95, top=0.9, bottom=0.1)
    save(fig, out)


def keyframe_times(t: np.ndarray, events: Sequence[float], n: int = 6) -> np.ndarray:
    """``n`` instants of a motion: start, end and the events (picks) first, evenly spaced otherwise."""
    base = list(events)[: max(0, n - 2)]
    out = sorted({float(t[0]), float(t[-1]), *map(float, base)})
    for s in np.linspace(t[0], t[-1], n + 2)[1:-1]:
        if len(out) >= n:
            break
        if min(abs(s - x) for x in out) > (t[-1] - t[0]) / (2 * n):
            out.append(float(s))
    return np.array(sorted(out)[:n])


def plot_keyframes(arm: str, design: Sequence[float], t: np.ndarray, q: np.ndarray, targets: np.ndarray,
                   events: Sequence[float], title: str, out: str | Path, failed: bool = False) -> None:
    """A strip of key frames of the motion (arm, tool path so far, targets), for print."""
    times = keyframe_times(t, events)
    Q = np.column_stack([np.interp(times, t, q[:, i]) for i in range(q.shape[1])])
    P = link_points(arm, design, Q)
    tool = link_points(arm, design, q[:: max(1, len(q) // 400)])[:, -1]
    tt = t[:: max(1, len(q) // 400)]
    allpts = np.vstack([P.reshape(-1, 3), tool] + ([np.asarray(targets)] if len(targets) else []))
    colour = FAIL if failed else CHOSEN
    cols = 3
    rows = int(np.ceil(len(times) / cols))
    fig = plt.figure(figsize=(6.7, 2.5 * rows + 0.3))
    for k, (s, Pk) in enumerate(zip(times, P)):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        if len(targets):
            ax.scatter(*np.asarray(targets).T, s=2, color=TARGETS, alpha=0.6, depthshade=False)
        done = tool[tt <= s + 1e-9]
        if len(done):
            ax.plot(*done.T, color="0.4", lw=0.8)
        _chain(ax, Pk, colour, "arm", lw=1.8)
        _box(ax, allpts, pad=0.0, zoom=1.35)
        ax.set_axis_off()
        ax.text2D(0.5, 0.95, f"t = {s:.2f} s", transform=ax.transAxes, ha="center", fontsize=7)
    fig.suptitle(title, fontsize=8, color=FAIL if failed else "k")
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.93, wspace=0.0, hspace=0.0)
    save(fig, out)


def box_edges(lo: Sequence[float], hi: Sequence[float]) -> list[list[list[float]]]:
    """The 12 edges of an axis-aligned box as point pairs."""
    c = [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    return [[c[i], c[j]] for i in range(8) for j in range(i + 1, 8)
            if sum(a != b for a, b in zip(c[i], c[j])) == 1]


def viewer_data(arm: str, design: Sequence[float], t: np.ndarray, q: np.ndarray, targets: np.ndarray,
                ghost: Sequence[float] | None = None, obstacles: Sequence[Sequence[Sequence[float]]] = (),
                events: Sequence[Mapping[str, Any]] = ()) -> dict[str, Any]:
    """The numbers the 3-D view draws: link points per frame, targets, obstacle edges."""
    tt, qq = resample(np.asarray(t, float), np.asarray(q, float))
    P = link_points(arm, design, qq)
    out = {"t": [round(float(x), 4) for x in tt], "frames": np.round(P, 5).tolist(),
           "targets": np.round(np.asarray(targets, float).reshape(-1, 3), 5).tolist(),
           "obstacles": [[[round(float(v), 5) for v in p] for p in e] for e in obstacles],
           "events": [{"t": round(float(e["t_s"]), 4), "label": str(e.get("label", ""))} for e in events]}
    if ghost is not None:
        out["ghost"] = np.round(link_points(arm, ghost, qq[:1])[0], 5).tolist()
    return out


VIEWER_JS = r"""
(function () {
  const D = JSON.parse(document.getElementById('viewer-data').textContent);
  const cv = document.getElementById('view'), ctx = cv.getContext('2d');
  const slider = document.getElementById('frame'), play = document.getElementById('play');
  const label = document.getElementById('time');
  let yaw = -0.9, pitch = 0.45, zoom = 1.0, frame = 0, playing = true, last = null, drag = null;
  const all = [].concat(D.targets, D.frames.flat(), D.obstacles.flat(), D.ghost || []);
  const lo = [0, 1, 2].map(k => Math.min(...all.map(p => p[k])));
  const hi = [0, 1, 2].map(k => Math.max(...all.map(p => p[k])));
  const c = lo.map((v, k) => (v + hi[k]) / 2);
  const r = Math.max(...hi.map((v, k) => v - lo[k])) / 2 || 1;
  slider.max = D.frames.length - 1;
  function project(p) {
    const x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    const x1 = Math.cos(yaw) * x - Math.sin(yaw) * y, y1 = Math.sin(yaw) * x + Math.cos(yaw) * y;
    const y2 = Math.cos(pitch) * y1 - Math.sin(pitch) * z, z2 = Math.sin(pitch) * y1 + Math.cos(pitch) * z;
    const s = 0.42 * Math.min(cv.width, cv.height) / r * zoom;
    return [cv.width / 2 + s * x1, cv.height / 2 - s * z2, y2];
  }
  function line(a, b, colour, w, dash) {
    const p = project(a), q = project(b);
    ctx.strokeStyle = colour; ctx.lineWidth = w; ctx.setLineDash(dash || []);
    ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
  }
  function dot(a, colour, size) {
    const p = project(a); ctx.fillStyle = colour;
    ctx.beginPath(); ctx.arc(p[0], p[1], size, 0, 2 * Math.PI); ctx.fill();
  }
  function draw() {
    ctx.clearRect(0, 0, cv.width, cv.height);
    const axes = [[r, 0, 0, '#d55e00', 'x'], [0, r, 0, '#009e73', 'y'], [0, 0, r, '#0072b2', 'z']];
    for (const [x, y, z, col, name] of axes) {
      const o = [lo[0], lo[1], lo[2]], e = [lo[0] + x * 0.4, lo[1] + y * 0.4, lo[2] + z * 0.4];
      line(o, e, col, 1); const p = project(e); ctx.fillStyle = col; ctx.font = '12px sans-serif';
      ctx.fillText(name, p[0] + 3, p[1] - 3);
    }
    for (const e of D.obstacles) line(e[0], e[1], '#777777', 1);
    for (const p of D.targets) dot(p, '#e69f00', 2.2);
    if (D.ghost) for (let i = 0; i + 1 < D.ghost.length; i++) line(D.ghost[i], D.ghost[i + 1], '#999999', 2, [5, 4]);
    const P = D.frames[frame];
    ctx.strokeStyle = '#555555'; ctx.lineWidth = 1; ctx.setLineDash([]); ctx.beginPath();
    for (let k = 0; k <= frame; k++) {
      const q = project(D.frames[k][D.frames[k].length - 1]);
      if (k === 0) ctx.moveTo(q[0], q[1]); else ctx.lineTo(q[0], q[1]);
    }
    ctx.stroke();
    for (let i = 0; i + 1 < P.length; i++) line(P[i], P[i + 1], D.colour || '#0072b2', 4);
    for (const p of P) dot(p, '#222222', 3);
    label.textContent = 't = ' + D.t[frame].toFixed(2) + ' s of ' + D.t[D.t.length - 1].toFixed(2) + ' s';
    slider.value = frame;
    window.viewerState = {frame: frame, frames: D.frames.length, playing: playing, drawn: true};
  }
  let clock = null;  // motion time shown [s]: advances with the wall clock while playing
  function tick(ts) {
    if (playing) {
      if (last === null || clock === null) { last = ts; clock = D.t[frame]; }
      clock += (ts - last) / 1000; last = ts;
      while (frame + 1 < D.t.length && D.t[frame + 1] <= clock) frame++;
      if (frame + 1 >= D.t.length && clock > D.t[D.t.length - 1]) { frame = 0; clock = D.t[0]; }
      draw();
    }
    requestAnimationFrame(tick);
  }
  cv.addEventListener('mousedown', e => { drag = [e.clientX, e.clientY, yaw, pitch]; });
  window.addEventListener('mouseup', () => { drag = null; });
  window.addEventListener('mousemove', e => {
    if (!drag) return;
    yaw = drag[2] + (e.clientX - drag[0]) * 0.01;
    pitch = Math.max(-1.5, Math.min(1.5, drag[3] + (e.clientY - drag[1]) * 0.01)); draw();
  });
  cv.addEventListener('wheel', e => { e.preventDefault(); zoom *= e.deltaY < 0 ? 1.1 : 1 / 1.1; draw(); },
                      {passive: false});
  slider.addEventListener('input', () => { frame = +slider.value; clock = null; playing = false; play.textContent = 'play'; draw(); });
  play.addEventListener('click', () => { playing = !playing; last = null; clock = null; play.textContent = playing ? 'pause' : 'play'; });
  draw(); requestAnimationFrame(tick);
})();
"""


def viewer_html(data: Mapping[str, Any], title: str, caption: str) -> str:
    """A self-contained page that plays ``data`` (:func:`viewer_data`): drag to turn, wheel to
    zoom, play/pause and a time slider. No external script, style or font."""
    e = html.escape
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{e(title)}</title>
<style>
body {{ font: 14px/1.4 "DejaVu Sans", sans-serif; margin: 0.6em; color: #111; }}
canvas {{ border: 1px solid #ccc; cursor: grab; max-width: 100%; }}
.controls {{ margin: 0.4em 0; }} .controls button {{ width: 5em; }}
.key span {{ margin-right: 1.2em; }} p.caption {{ max-width: 62em; color: #333; }}
</style></head><body>
<h2>{e(title)}</h2>
<p class="caption">{e(caption)}</p>
<canvas id="view" width="720" height="540"></canvas>
<div class="controls"><button id="play" type="button">pause</button>
<input id="frame" type="range" min="0" max="0" value="0" style="width: 30em">
<span id="time"></span></div>
<p class="key"><span style="color:{CHOSEN}">━ arm (FMU motion)</span><span style="color:{INITIAL}">┅ arm file's design</span>
<span style="color:{TARGETS}">● targets</span><span style="color:#555">─ tool path</span><span style="color:#777">□ keep-out</span></p>
<p>Drag to turn, scroll to zoom.</p>
<script id="viewer-data" type="application/json">{payload}</script>
<script>{VIEWER_JS}</script>
</body></html>
"""


# --- the card: numbers of one chosen design beside the arm file's and the paper's ----------


def _row(summary: Mapping[str, Any], prefix: str) -> Mapping[str, Any] | None:
    return next((h for h in summary.get("headline", []) if h["quantity"].startswith(prefix)), None)


# Card numbers that mean the same in a study and a codesign case (compared side by side)
KEYS = {"reachability": "reach", "sigma": "sigma", "total_length": "length"}


def _num(quantity: str, unit: str, arm_file=None, paper=None, chosen=None, note: str = "",
         key: str = "") -> dict[str, Any]:
    f = lambda x: None if x is None else float(x)  # noqa: E731
    return {"quantity": quantity, "unit": unit, "arm_file": f(arm_file), "paper": f(paper), "chosen": f(chosen),
            "note": note, "key": key or KEYS.get(quantity, "")}


def fmu_verdict(check: Mapping[str, Any]) -> dict[str, Any]:
    """Passed trajectories of an FMU check and the first failure's reason."""
    tr = check.get("trajectories", [])
    failed = [t for t in tr if not t.get("passed")]
    reason = (failed[0].get("reasons") or [failed[0].get("reason", "")])[0] if failed else ""
    return {"passed": len(tr) - len(failed), "of": len(tr), "ok": not failed and bool(tr),
            "reason": reason, "worst_tool_error_m": max((t.get("max_tool_position_error_m") or 0.0 for t in tr),
                                                        default=None)}


def card_codesign(case: str, arm, optimum: Mapping[str, Any], summary: Mapping[str, Any],
                  check: Mapping[str, Any]) -> dict[str, Any]:
    """The card of a codesign case: design variables, reach, objectives, torque, FMU verdict."""
    ch, ini = optimum["chosen"], optimum["initial"]
    paper = (optimum.get("reference_designs") or {}).get("paper_optimum")
    variables = [{"name": n, "unit": "mm", "arm_file": float(ini[f"{n}_mm"]),
                  "paper": None if paper is None else float(paper[f"{n}_mm"]), "chosen": float(ch[f"{n}_mm"])}
                 for n in arm.design_names]
    numbers = [_num("reachability", "%", 100 * ini["reachability"], None if paper is None else 100 * paper["reachability"],
                    100 * ch["reachability"], "posture-free reach over the case's targets")]
    for n, meta in optimum["objectives"].items():
        if n in ch:
            numbers.append(_num(n, meta["unit"], ini.get(n), None if paper is None else paper.get(n), ch[n],
                                f"{meta['sense']}imised"))
    tq = _row(summary, "peak joint torque of the motion")
    if tq is not None:
        numbers.append(_num("peak torque / motor limit (FMU motion)", "-", chosen=tq["ours"], note=tq["note"]))
    conv = optimum.get("converged_at")
    return {"design": f"codesign_{case}", "title": f"codesign case {case}", "arm": arm.name,
            "summary": f"codesign/{case}", "variables": variables, "numbers": numbers,
            "optimiser": (f"NSGA-II converged at generation {conv}" if conv
                          else f"NSGA-II stopped at its generation cap ({optimum['optimiser']['n_gen']})"),
            "fmu": {**fmu_verdict(check), "motion_design": "the chosen design"}}


def card_tomato_harvest(arm, optimum: Mapping[str, Any], summary: Mapping[str, Any],
                        check: Mapping[str, Any]) -> dict[str, Any]:
    """The card of tomato_harvest's study optimum (Peng et al. 2024)."""
    ch, ref = optimum["chosen"], optimum["reference_designs"]
    paper = summary["details"]["paper"]
    ini, pap = ref.get("initial", {}), ref.get("paper_optimum", {})
    variables = [{"name": n, "unit": "mm", "arm_file": ini.get(n), "paper": paper.get(n), "chosen": float(ch[n])}
                 for n in arm.design_names]
    reach = {k: _row(summary, f"reachability of {w}") for k, w in
             (("initial", "the initial"), ("paper", "the paper's"), ("ours", "our optimum"))}
    numbers = [
        _num("reachability (task poses)", "%", key="reach", arm_file=reach["initial"] and reach["initial"]["ours"],
             paper=reach["paper"] and reach["paper"]["paper"], chosen=reach["ours"] and reach["ours"]["ours"],
             note=
             "paper: 92.88 % for its own optimum; ours at the paper's optimum: "
             + (f"{reach['paper']['ours']:.2f} %" if reach["paper"] else "–")),
        _num("sigma (Eq. 11)", "deg", ini.get("sigma_deg"), paper.get("sigma"), ch["sigma_deg"],
             f"ours at the paper's optimum: {pap.get('sigma_deg', float('nan')):.2f} deg", key="sigma"),
        _num("L = d1 + d3 + d5 + d7", "mm", ini.get("L_mm"), paper.get("L_table4"), ch["L_mm"], "Table 4 sum",
             key="length"),
    ]
    change = optimum.get("last_change")
    n_gen = optimum["nsga2"]["n_gen"]
    conv = (f"NSGA-II stopped at its {n_gen}-generation cap, best weighted objective still changing by {change:.3g} "
            "(unconverged)" if change is not None and change >= 1e-6 else f"NSGA-II, {n_gen} generations")
    return {"design": "tomato_harvest", "title": "tomato_harvest study optimum", "arm": arm.name,
            "summary": "tomato_harvest", "variables": variables, "numbers": numbers, "optimiser": conv,
            "fmu": {**fmu_verdict(check), "motion_design": "the chosen design"}}


def card_tomato_prune(arm, optimise: Mapping[str, Any], summary: Mapping[str, Any],
                      check: Mapping[str, Any]) -> dict[str, Any]:
    """The card of tomato_prune's designed travels (Ma et al. 2024): d1max, d4max."""
    d1, d4 = (1e3 * float(x) for x in optimise["design_m"])
    rows = {k: _row(summary, f"optimal {k}") for k in ("d1max", "d4max")}
    p0 = dict(zip(arm.design_names, arm.p0 * 1e3))
    variables = [{"name": k, "unit": "mm", "arm_file": p0.get(k), "paper": rows[k] and rows[k]["paper"], "chosen": v}
                 for k, v in (("d1max", d1), ("d4max", d4))]
    v_paper = _row(summary, "reachability v at the paper's design")
    numbers = [
        _num("reachability v", "%", 100 * optimise["v_search_bounds"], v_paper and v_paper["paper"],
             100 * optimise["v_design"], "arm file's column: v at the search bounds; ours at the paper's design "
             + (f"{v_paper['ours']:.2f} %" if v_paper else "–")),
        _num("d1max + d4max", "mm", sum(p0.get(k, 0.0) for k in ("d1max", "d4max")),
             (rows["d1max"]["paper"] + rows["d4max"]["paper"]) if all(rows.values()) else None, d1 + d4, "minimax objective"),
    ]
    return {"design": "tomato_prune", "title": "tomato_prune study optimum", "arm": arm.name,
            "summary": "tomato_prune", "variables": variables, "numbers": numbers,
            "optimiser": f"smallest d1max + d4max keeping v within {optimise['loss_pct']} pp of v at the bounds",
            "fmu": {**fmu_verdict(check), "motion_design": "the paper's design (the study plans its motions there)"}}


def build_card(spec: Mapping[str, Any], inp: Any, out: Any) -> dict[str, Any]:
    """Rule design_card's work: the card (JSON), drawing, key-frame strip and 3-D view of one
    chosen design (``spec["arm"]``: the arm's name or file path, as the case gives it). ``inp`` has ``design``, ``summary``, ``check``, ``targets``, ``simulated``;
    ``out`` has ``card``, ``drawing``, ``keyframes``, ``view`` (Snakemake's objects or any with
    those attributes). A case whose chosen design reaches nothing has no motion: the card shows
    the design at its home posture in one frame and says so."""
    from casadi_models import load_arm
    from pipeline.arms.urdf_check import chosen_design

    arm = load_arm(spec["arm"])
    data, summary, check = (json.loads(Path(f).read_text()) for f in (inp.design, inp.summary, inp.check))
    kind = spec["kind"]
    chosen = arm.design_vector(chosen_design(kind, data, arm))
    obstacles = []
    if kind == "codesign":
        card = card_codesign(spec["case"], arm, data, summary, check)
        t = pd.read_parquet(inp.targets)
        targets = t[["T03", "T13", "T23"]].to_numpy(float)
        from pipeline.toolkit.tasks import load_task

        task = load_task(spec["task"])
        Minv = np.linalg.inv(task.mount) if task.frame == "world" else np.eye(4)
        for v in task.keep_out:
            if v["kind"] == "box":
                c = np.array([[a, b, z, 1] for a in v["x"] for b in v["y"] for z in v["z"]])
                cb = (Minv @ c.T).T[:, :3]
                obstacles += box_edges(cb.min(axis=0), cb.max(axis=0))
    elif kind == "tomato_harvest":
        card = card_tomato_harvest(arm, data, summary, check)
        targets = pd.read_parquet(inp.targets)[["O_x", "O_y", "O_z"]].to_numpy(float)
    else:
        card = card_tomato_prune(arm, data, summary, check)
        targets = np.load(inp.targets)["points"]
    if check["trajectories"]:
        motion = read_motion(inp.simulated, arm.n)
    else:  # a case that reaches nothing has no motion: the design at its home posture, one frame
        home = np.clip(np.zeros(arm.n), *arm.joint_limits(chosen))
        motion = {"name": None, "t": np.zeros(1), "q": home[None, :]}
    tr = next((r for r in check["trajectories"] if r["name"] == motion["name"]), {})
    events = tr.get("picks", [])
    # the FMU's motion is of the design the check simulated (tomato_prune: the paper's travels)
    motion_p = arm.design_vector(check["design"]) if check.get("design") else chosen
    k0 = int(np.argmin(np.abs(motion["t"] - events[0]["t_s"]))) if events else 0
    q0 = motion["q"][k0]
    title = f"{card['title']} ({arm.name})"
    moved = motion["name"] is not None
    plot_design(spec["arm"], chosen, arm.p0, q0, targets, title, out.drawing,
                  posture=(f"posture at t = {motion['t'][k0]:.2f} s of FMU motion {motion['name']}" if moved
                           else "home posture (no motion: the design reaches no target)"))
    failed = moved and not tr.get("passed", True)
    plot_keyframes(spec["arm"], motion_p, motion["t"], motion["q"], targets, [e["t_s"] for e in events],
                     (f"{card['title']}: FMU motion {motion['name']}" + (" (FAILED)" if failed else "")) if moved
                     else f"{card['title']}: no motion (the design reaches no target)",
                     out.keyframes, failed=failed)
    view = viewer_data(spec["arm"], motion_p, motion["t"], motion["q"], targets, ghost=arm.p0,
                         obstacles=obstacles, events=events)
    view["colour"] = FAIL if failed else CHOSEN
    cap = (f"Arm {arm.name}, {card['fmu']['motion_design']}; FMU motion {motion['name']} "
           f"({motion['t'][-1]:.2f} s, {'FAILED: ' + card['fmu']['reason'] if failed else 'passed the FMU check'}); "
           f"{len(targets)} targets, base frame [m]." if moved else
           f"Arm {arm.name} at its home posture: the chosen design reaches none of its {len(targets)} targets, "
           "so there is no motion to co-simulate; base frame [m].")
    Path(out.view).write_text(viewer_html(view, title, cap))
    card.update({"motion": {"name": motion["name"], "duration_s": float(motion["t"][-1]),
                            "passed": (not failed) if moved else None},
                 "files": {"drawing": out.drawing, "keyframes": out.keyframes, "view": out.view}})
    Path(out.card).write_text(json.dumps(card, indent=2, allow_nan=False) + "\n")
    print(f"{card['title']}: {len(targets)} targets, motion {motion['name']}, FMU {card['fmu']}")
    return card
