"""Study plots (each response against each factor, a tornado chart) and the HTML study report.

Tornado: per case and response, the linear main effect of each factor over its range: a least-squares
plane response = a + sum b_i x_i over the runs of the case with a value, effect_i = b_i (max_i - min_i).
A plane through a grid or OFAT design gives each factor's mean change; the chart says nothing about
interactions or curvature.
"""

from __future__ import annotations

import datetime
from pathlib import Path

import numpy as np

RESPONSES = {"hit_ms": "HIT [ms]", "hivel": "HIVel [m/s]", "wad_mm": "WAD [mm]"}


def main_effects(rows: list[dict], factors: list, case: str, response: str) -> dict[str, float]:
    """factor -> linear main effect over its range (module docstring); {} without enough runs."""
    sel = [r for r in rows if r.get("case") == case and r.get(response) is not None]
    names = [f.name for f in factors]
    if len(sel) < 2:
        return {}
    x = np.array([[float(r[n]) for n in names] for r in sel])
    y = np.array([float(r[response]) for r in sel])
    span = x.max(axis=0) - x.min(axis=0)
    use = span > 0
    if not use.any():
        return {}
    a = np.column_stack([np.ones(len(y)), x[:, use]])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    eff = dict.fromkeys(names, 0.0)
    for n, b, s in zip(np.array(names)[use], coef[1:], span[use], strict=True):
        eff[str(n)] = float(b * s)
    return eff


def _cases(rows) -> list[str]:
    return list(dict.fromkeys(r["case"] for r in rows if r.get("case")))


def plot_responses(rows, factors, path: Path) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = _cases(rows)
    if not cases:
        return None
    fig, axes = plt.subplots(
        len(RESPONSES), len(factors), figsize=(3.2 * len(factors), 2.6 * len(RESPONSES)), squeeze=False
    )
    for i, (resp, label) in enumerate(RESPONSES.items()):
        for j, f in enumerate(factors):
            ax = axes[i][j]
            for c in cases:
                pts = [(r[f.name], r[resp]) for r in rows if r.get("case") == c and r.get(resp) is not None]
                if pts:
                    xs, ys = zip(*sorted(pts), strict=True)
                    ax.plot(xs, ys, "o-" if len(set(xs)) == len(xs) else "o", ms=4, label=c)
            if i == len(RESPONSES) - 1:
                ax.set_xlabel(f.name)
            if j == 0:
                ax.set_ylabel(label)
            ax.grid(alpha=0.3)
    if axes[0][0].get_legend_handles_labels()[0]:
        axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def plot_tornado(rows, factors, path: Path) -> tuple[Path | None, dict]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = _cases(rows)
    effects = {(c, r): main_effects(rows, factors, c, r) for c in cases for r in ("hit_ms", "hivel")}
    if not any(effects.values()):
        return None, effects
    fig, axes = plt.subplots(
        len(cases), 2, figsize=(9, 0.6 + 0.45 * len(factors) * len(cases)), squeeze=False
    )
    for i, c in enumerate(cases):
        for j, r in enumerate(("hit_ms", "hivel")):
            ax = axes[i][j]
            eff = effects[(c, r)]
            order = sorted(eff, key=lambda n: abs(eff[n]))
            ax.barh(
                order, [eff[n] for n in order], color=["#cf222e" if eff[n] < 0 else "#1a7f37" for n in order]
            )
            ax.axvline(0.0, color="k", lw=0.8)
            ax.set_title(f"{c}: {RESPONSES[r]} main effect", fontsize=9)
            ax.tick_params(labelsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path, effects


def write_report(study, res, out: Path, opts) -> dict[str, Path]:
    """study_responses.png, study_tornado.png, study.html (templates/study.xhtml.j2)."""
    from pedcert import __version__
    from pedcert.report.dossier import environment
    from pedcert.study.table import NO_PARQUET, parquet_engine

    out = Path(out)
    files: dict[str, Path] = {}
    rows = res.rows
    p = plot_responses(rows, study.factors, out / "study_responses.png")
    if p:
        files["responses"] = p
    t, effects = plot_tornado(rows, study.factors, out / "study_tornado.png")
    if t:
        files["tornado"] = t
    peak_cols = sorted({k for r in rows for k in r if k.startswith("peak_")})
    q_cols = sorted({k for r in rows for k in r if k.startswith("q_")})
    html = (
        environment()
        .get_template("study.xhtml.j2")
        .render(
            study=study,
            res=res,
            rows=rows,
            opts=opts,
            version=__version__,
            created=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            effects={f"{c} {r}": e for (c, r), e in effects.items() if e},
            peak_cols=peak_cols,
            q_cols=q_cols,
            parquet=parquet_engine(),
            no_parquet=NO_PARQUET,
            images={k: v.name for k, v in files.items()},
        )
    )
    files["html"] = out / "study.html"
    files["html"].write_text(html, encoding="utf-8")
    return files
