#!/usr/bin/python3
"""Plots of a campaign store (mpsquake campaign FILE --out DIR --report):
one PNG per metric against each parameter, DIR/report-<metric>-vs-<parameter>.png.
Done samples are dots (coloured by motion when the campaign has a motion
axis); unstable and failed samples are marked on the axis at the bottom.

    plot_campaign.py DIR
"""
import os
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIXED = {"hash", "idx", "status", "message", "motion", "overrides", "particle_steps", "steps", "t_end",
         "early_stop", "series", "wall_s", "resumed", "host", "updated"}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    db = sqlite3.connect(f"file:{os.path.join(d, 'campaign.sqlite')}?mode=ro", uri=True)
    cols = [r[1] for r in db.execute("PRAGMA table_info(samples)")]
    types = {r[1]: (r[2] or "").upper() for r in db.execute("PRAGMA table_info(samples)")}
    extra = [c for c in cols if c not in FIXED]
    metrics = [c for c in extra if types[c] == "REAL"]
    params = [c for c in extra if types[c] != "REAL"]
    rows = [dict(zip(cols, r)) for r in db.execute("SELECT * FROM samples ORDER BY idx")]
    motions = sorted({r["motion"] for r in rows if r["motion"]})
    written = 0
    for m in metrics:
        for p in params:
            xs = [r[p] for r in rows]
            if not all(isinstance(x, (int, float)) for x in xs if x is not None):
                continue
            fig, ax = plt.subplots(figsize=(6, 4))
            groups = motions or [None]
            for g in groups:
                pts = [(r[p], r[m]) for r in rows if r["status"] == "done" and r[m] is not None
                       and (g is None or r["motion"] == g)]
                if pts:
                    ax.plot(*zip(*pts), "o", ms=4, label=g or "done")
            bad = [r[p] for r in rows if r["status"] in ("unstable", "failed")]
            if bad:
                ax.plot(bad, [0] * len(bad), "x", color="red", transform=ax.get_xaxis_transform(),
                        clip_on=False, label="unstable / failed")
            ax.set_xlabel(p)
            ax.set_ylabel(m)
            n = sum(r["status"] == "done" for r in rows)
            ax.set_title(f"{m} against {p} ({n} of {len(rows)} samples done)", fontsize=9)
            ax.grid(alpha=0.3)
            if len(groups) > 1 or bad:
                ax.legend(fontsize=7)
            fig.tight_layout()
            safe = lambda s: "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in s)
            fig.savefig(os.path.join(d, f"report-{safe(m)}-vs-{safe(p)}.png"), dpi=110)
            plt.close(fig)
            written += 1
    print(f"plot_campaign: {written} plots in {d}")


if __name__ == "__main__":
    main()
