"""Figures and the report fragment of a study folder (finished or partial).

For the recruitment trade-off (any study with ``arm.load_mass``, ``efficiency`` and
``rms_error_deg``): ``figures/tradeoff.png``, efficiency (Eq 2.16) against RMS tracking
error, one panel per load, every finished case coloured by motor-unit layout, the Pareto
front (no other case has both higher efficiency and lower error) and the thesis's
operating point (sec 2.5.4: upshift at 90 % of P_S, downshift to 80 %, i.e. 40 % from RL2;
3 units of 2 fibers; 827 kPa) marked; and ``report/tradeoff.md``, the numbers read off
the table for the reproduction report's section "Beyond the thesis: the
efficiency-tracking trade-off".
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from . import results  # noqa: E402
from .errors import SweepError  # noqa: E402

#: The thesis's operating point (sec 2.5.4, 2.6.1).
THESIS = {
    "recruitment.mode": 1,
    "recruitment.upshift_fraction": 0.90,
    "recruitment.post_downshift_fraction": 0.80,
    "bundle.units": 3,
    "bundle.fibers_per_unit": 2,
    "supply.pressure": 827370.0,
}


def pareto(points):
    """Indices of the non-dominated points of (error, efficiency) pairs: lower error and
    higher efficiency are better; sorted by error."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], -points[i][1]))
    front, best = [], float("-inf")
    for i in order:
        if points[i][1] > best:
            front.append(i)
            best = points[i][1]
    return front


def _matches(row, point):
    for k, v in point.items():
        if k not in row or row[k] is None:
            return False
        if isinstance(v, float) and abs(row[k] - v) > 1e-9 * max(1.0, abs(v)):
            return False
        if not isinstance(v, float) and row[k] != v:
            return False
    return True


def _layout(r):
    if r.get("recruitment.mode") == 0:
        return f"SEM, {r['bundle.units'] * r['bundle.fibers_per_unit']} fibers"
    return f"VR {r['bundle.units']} x {r['bundle.fibers_per_unit']}"


def _describe(r):
    if r.get("recruitment.mode") == 0:
        return f"{_layout(r)} at {r['supply.pressure'] / 1e3:.0f} kPa"
    return f"{_layout(r)}, up {100 * r['recruitment.upshift_fraction']:.0f} % / down {100 * r['recruitment.post_downshift_fraction']:.0f} %, {r['supply.pressure'] / 1e3:.0f} kPa"


def plot(out):
    """Writes the study folder's figures and fragment; returns their paths."""
    meta = results.read_meta(out)
    table = results.read(out)
    if table is None:
        raise SweepError(f"{out}: no results yet")
    rows = table.to_pylist()
    ok = [r for r in rows if r["status"] == "ok"]
    need = {"arm.load_mass", "efficiency", "rms_error_deg"}
    if not ok or not need <= set(ok[0]):
        raise SweepError(f"{out}: the trade-off figure needs columns {sorted(need)} in finished rows")
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    os.makedirs(os.path.join(out, "report"), exist_ok=True)
    loads = sorted({r["arm.load_mass"] for r in ok})
    layouts = sorted({_layout(r) for r in ok}, key=lambda s: (s.startswith("SEM"), s))
    colours = {lay: plt.get_cmap("tab10")(i % 10) for i, lay in enumerate(layouts)}
    ncol = min(3, len(loads))
    nrow = -(-len(loads) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(5.2 * ncol, 4.2 * nrow), squeeze=False)
    per_load = []
    for ax, load in zip(axes.flat, loads):
        rs = [r for r in ok if r["arm.load_mass"] == load]
        pts = [(r["rms_error_deg"], 100.0 * r["efficiency"]) for r in rs]
        for lay in layouts:
            sel = [p for p, r in zip(pts, rs) if _layout(r) == lay]
            if sel:
                ax.scatter([p[0] for p in sel], [p[1] for p in sel], s=12, alpha=0.6, color=colours[lay], label=lay, marker="s" if lay.startswith("SEM") else "o")
        front = pareto(pts)
        fx = [pts[i][0] for i in front]
        fy = [pts[i][1] for i in front]
        ax.step(fx, fy, where="post", color="black", lw=1.2, label="Pareto front")
        ax.scatter(fx, fy, s=40, facecolor="none", edgecolor="black", lw=1.0, zorder=4)
        thesis = [r for r in rs if _matches(r, THESIS)]
        if thesis:
            t = thesis[0]
            ax.scatter([t["rms_error_deg"]], [100 * t["efficiency"]], marker="*", s=260, color="gold", edgecolor="black", zorder=5, label="thesis: 90 % / 40 %, 3 x 2, 827 kPa")
        ax.set_title(f"{load:.2f} kg")
        ax.set_xlabel("RMS tracking error (deg)")
        ax.set_ylabel("efficiency, Eq 2.16 (%)")
        ax.grid(alpha=0.3)
        per_load.append((load, rs, pts, front, thesis[0] if thesis else None))
    for ax in list(axes.flat)[len(loads) :]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    seen = dict(zip(labels, handles))
    for ax in axes.flat[1 : len(loads)]:
        h, lab = ax.get_legend_handles_labels()
        seen.update(zip(lab, h))
    target = axes.flat[len(loads)] if len(loads) < nrow * ncol else axes.flat[0]
    target.legend(seen.values(), seen.keys(), loc="center" if len(loads) < nrow * ncol else "best", fontsize=8)
    fig.suptitle(f"{meta['name']}: efficiency vs tracking error per load ({len(ok)} cases)")
    fig.tight_layout()
    png = os.path.join(out, "figures", "tradeoff.png")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    md = os.path.join(out, "report", "tradeoff.md")
    with open(md, "w") as f:
        f.write(fragment(meta, rows, ok, per_load))
    return [png, md]


def fragment(meta, rows, ok, per_load):
    """The report section's text (Markdown, no heading): what ran and the numbers."""
    failed = len(rows) - len(ok)
    s = [
        f"Study `{meta['name']}` ({os.path.basename(meta['study_file'])}): {len(rows)} of its {meta['cases']} cases in the table, "
        f"{len(ok)} finished, {failed} failed; FMI {meta['fmi_version']} archive, token `{meta['instantiation_token']}`, "
        f"0..{meta['stop_time']:g} s at {meta['step'] * 1e3:g} ms, measured from {meta['measure_from']:g} s. "
        "The sec 2.6.1 lift on the FMU's built-in arm with the shipped scenarios' controller (chapter 2 lift tuning, "
        "`controller.gain_source = 1`, in the hardware ultimate-gain set, `controller.gain_set = 1`); other layouts "
        "reuse the 3 x 2 rig's per-level gains. Efficiency is Eq 2.16 over the measured cycles (positive work Eq 2.19 "
        "over the fluid energy taken from the rail, Eq 2.20); the error is the RMS of reference minus angle. "
        "A case is on the Pareto front when no other case at that load has both a higher efficiency and a lower error.",
        "",
        "| load (kg) | thesis point: efficiency, RMS error, shifts/cycle | cases dominating it | best efficiency at <= its error | lowest error at >= its efficiency | SEM 6 fibers, 827 kPa |",
        "|---|---|---|---|---|---|",
    ]
    notes = []
    for load, rs, pts, front, t in per_load:
        sem = [r for r in rs if r.get("recruitment.mode") == 0 and r.get("bundle.units", 1) * r.get("bundle.fibers_per_unit", 6) == 6 and abs(r.get("supply.pressure", 0) - 827370.0) < 1]
        sem_s = f"{100 * sem[0]['efficiency']:.1f} %, {sem[0]['rms_error_deg']:.2f} deg" if sem else "-"
        if t is None:
            s.append(f"| {load:.2f} | not in the study | - | - | - | {sem_s} |")
            continue
        te, tr = t["efficiency"], t["rms_error_deg"]
        dom = [r for r in rs if r["efficiency"] > te and r["rms_error_deg"] < tr]
        better_eff = max((r for r in rs if r["rms_error_deg"] <= tr), key=lambda r: r["efficiency"])
        better_err = min((r for r in rs if r["efficiency"] >= te), key=lambda r: r["rms_error_deg"])
        spc = t.get("shifts_per_cycle")
        spc_s = f", {spc:.1f}" if spc is not None else ""
        s.append(
            f"| {load:.2f} | {100 * te:.1f} %, {tr:.2f} deg{spc_s} | {len(dom)} of {len(rs)} | "
            f"{100 * better_eff['efficiency']:.1f} % ({_describe(better_eff)}) | {better_err['rms_error_deg']:.2f} deg ({_describe(better_err)}) | {sem_s} |"
        )
        on = not dom  # no case has both a higher efficiency and a lower error
        notes.append((load, on, len(dom), 100 * (better_eff["efficiency"] - te), tr - better_err["rms_error_deg"]))
    s.append("")
    if notes:
        on = [n for n in notes if n[1]]
        parts = []
        for load, is_on, nd, de, dr in notes:
            if is_on:
                parts.append(f"{load:.2f} kg: on the front")
            else:
                parts.append(f"{load:.2f} kg: {nd} cases dominate it (up to {de:+.1f} points of efficiency at no more error, or {dr:.2f} deg less error at no less efficiency)")
        s.append(
            f"Where the thesis's 90 % / 40 % thresholds sit: on the front at {len(on)} of {len(notes)} loads. " + "; ".join(parts) + "."
        )
        s.append("")
    return "\n".join(s)
