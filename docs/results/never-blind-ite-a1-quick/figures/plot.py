#!/usr/bin/python3
"""Draws the figures of a `tres report` (Koos et al. 2013, Figs. 9-12, the Pareto fronts,
and the trials-to-quality curves of the algorithms after the paper).

Usage: python3 plot.py FIGURES_DIR

Reads FIGURES_DIR/data/*.json, written by `tres report` (every statistic -- quartiles,
whiskers, medians, shares -- is computed there, in C++; this script only draws), and writes
FIGURES_DIR/NAME.png and NAME.svg for each data file that has something to draw.
`tres report` embeds this file and writes it as FIGURES_DIR/plot.py, so a report directory
can be redrawn on its own (Debian: apt-get install python3-matplotlib).
"""
import itertools
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "svg.fonttype": "none",
    "svg.hashsalt": "tres",  # fixed element ids: the same data draws the same file
})

TRESILIENCE = "#c0392b"
OTHERS = "#4a6fa5"
REFERENCE = "#333333"


def load(directory, name):
    path = os.path.join(directory, "data", name + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def save(fig, directory, name):
    for extension, metadata in (("png", {}), ("svg", {"Date": None})):
        fig.savefig(os.path.join(directory, name + "." + extension), dpi=150,
                    bbox_inches="tight", metadata=metadata)
    plt.close(fig)


def panel_grid(count, width=4.0, height=3.3, columns=3):
    columns = min(columns, count)
    rows = math.ceil(count / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, height * rows),
                             squeeze=False)
    flat = [ax for row in axes for ax in row]
    for ax in flat[count:]:
        ax.set_visible(False)
    return fig, flat[:count]


def two_line_label(label):
    """'Local search (tests)' -> 'Local search\\ntests'."""
    return label.replace(" (", "\n").replace(")", "")


def draw_boxes(ax, boxes, highlight="T-Resilience"):
    """Boxes from precomputed statistics (Axes.bxp), every run drawn as a dot."""
    drawable = [b for b in boxes if "med" in b]
    positions = list(range(1, len(drawable) + 1))
    # Every run is drawn as a dot, so the fliers need no marker of their own.
    artists = ax.bxp(drawable, positions=positions, widths=0.55, showfliers=False,
                     patch_artist=True, medianprops={"color": "black", "linewidth": 1.4})
    for patch, box in zip(artists["boxes"], drawable):
        red = box["label"].startswith(highlight)
        patch.set_facecolor(TRESILIENCE if red else OTHERS)
        patch.set_alpha(0.35)
    for position, box in zip(positions, drawable):
        count = len(box["points"])
        offsets = [0.16 * ((i + 0.5) / count - 0.5) for i in range(count)]
        ax.plot([position + o for o in offsets], box["points"], "o", color="black",
                markersize=2.5, alpha=0.7, zorder=3)
    ax.set_xticks(positions)
    ax.set_xticklabels(["%s\nn=%d" % (two_line_label(b["label"]), b["n"]) for b in drawable])


def reference_lines(ax, panel):
    handles = []
    if panel.get("reference_true") is not None:
        handles.append(ax.axhline(panel["reference_true"], color=REFERENCE, linestyle="--",
                                  linewidth=1, label="reference gait, ground truth"))
    if panel.get("reference_estimate") is not None:
        handles.append(ax.axhline(panel["reference_estimate"], color=REFERENCE, linestyle="-",
                                  linewidth=1, label="reference gait, on-board estimate"))
    return handles


def fig9_trajectories(directory):
    panels = load(directory, "fig9_trajectories")
    if not panels:
        return
    fig, axes = panel_grid(len(panels), width=3.6, height=3.0)
    for ax, panel in zip(axes, panels):
        for key, style, label in (("reference", "--", "reference gait"),
                                  ("tresilience", "-", "T-Resilience (median run, %.2f m)"
                                   % panel["distance"])):
            points = panel[key]
            if not points:
                continue
            xs = [0.0] + [p[0] for p in points]
            ys = [0.0] + [p[1] for p in points]
            color = TRESILIENCE if key == "tresilience" else REFERENCE
            ax.plot(xs, ys, style, color=color, linewidth=1.5, label=label)
            ax.plot(xs[-1], ys[-1], "o", color=color, markersize=3)
        ax.plot(0, 0, "k+", markersize=6)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlim(-0.2, 0.9)
        ax.set_ylim(-0.3, 0.45)
        ax.axhline(0, color="#bbbbbb", linewidth=0.5, zorder=0)
        ax.set_title(panel["title"])
        ax.set_xlabel("Forward displacement (m)")
        ax.set_ylabel("Lateral displacement (m)")
        ax.legend(loc="upper left", frameon=False)
    fig.suptitle("Fig. 9: typical trajectories (median performance), 3 s", y=1.0)
    fig.tight_layout()
    save(fig, directory, "fig9_trajectories")


def common_limits(panels, keys=("reference_true", "reference_estimate")):
    """One y range for every panel, as the paper's Fig. 10, so cases compare at a glance."""
    values = [0.0]
    for panel in panels:
        for box in panel["boxes"]:
            values += box["points"]
        values += [panel[k] for k in keys if panel.get(k) is not None]
    span = max(values) - min(values)
    return min(values) - 0.08 * span, max(values) + 0.08 * span


def figure_legend(fig, axes, columns=None):
    handles, labels = [], []
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=columns or len(handles),
                   frameon=False, bbox_to_anchor=(0.5, -0.04))


def fig10_distances(directory):
    panels = load(directory, "fig10_distances")
    if not panels:
        return
    widest = max(len(p["boxes"]) for p in panels)
    fig, axes = panel_grid(len(panels), width=max(3.0, 0.75 * widest + 1.2), height=3.6)
    low, high = common_limits(panels)
    for ax, panel in zip(axes, panels):
        draw_boxes(ax, panel["boxes"])
        reference_lines(ax, panel)
        ax.set_ylim(low, high)
        ax.set_title(panel["title"])
        ax.set_ylabel("Forward displacement in 3 s (m)")
        ax.axhline(0, color="#bbbbbb", linewidth=0.5, zorder=0)
    fig.suptitle("Fig. 10: ground-truth distance per case and algorithm", y=1.0)
    fig.tight_layout()
    figure_legend(fig, axes)
    save(fig, directory, "fig10_distances")


def fig11_predefined(directory):
    panels = load(directory, "fig11_predefined")
    if not panels:
        return
    fig, axes = panel_grid(len(panels), width=4.2, height=3.6)
    for ax, panel in zip(axes, panels):
        draw_boxes(ax, panel["boxes"])
        reference_lines(ax, panel)
        ax.set_title(panel["title"])
        ax.set_ylabel("Forward displacement in 3 s (m)")
        ax.axhline(0, color="#bbbbbb", linewidth=0.5, zorder=0)
    fig.suptitle("Fig. 11: predefined controllers against T-Resilience", y=1.0)
    fig.tight_layout()
    figure_legend(fig, axes)
    save(fig, directory, "fig11_predefined")


def fig12_time(directory):
    data = load(directory, "fig12_time")
    if not data or not data["bars"]:
        return
    bars = data["bars"]
    fig, (shares, robot) = plt.subplots(1, 2, figsize=(max(7.0, 1.9 * len(bars)), 3.6))
    positions = list(range(len(bars)))
    robot_share = [b["robot_share_percent"] for b in bars]
    optimization = [b["optimization_share_percent"] for b in bars]
    shares.bar(positions, robot_share, color="#2c3e50", width=0.6, label="experiments (robot)")
    shares.bar(positions, optimization, bottom=robot_share, color="#95a5a6", width=0.6,
               label="optimization (computing)")
    shares.set_xticks(positions)
    shares.set_xticklabels(["%s\n~%.0f min" % (two_line_label(b["label"]), b["duration_min"])
                            for b in bars])
    shares.set_ylim(0, 100)
    shares.set_ylabel("Distribution of time (%)")
    shares.set_title("(a) Share of duration (median; no sensing time)")
    shares.legend(loc="upper center", bbox_to_anchor=(0.5, -0.28), ncol=2, frameon=False)
    draw_boxes(robot, [b["robot_box"] for b in bars])
    robot.set_ylim(bottom=0)
    robot.set_ylabel("Experimental time (min)")
    robot.set_title("(b) Robot time per run")
    fig.suptitle("Fig. 12: robot time against optimization time, cases %s"
                 % ", ".join(data["groups"]), y=1.02)
    fig.tight_layout()
    save(fig, directory, "fig12_time")


def pareto_fronts(directory):
    panels = load(directory, "pareto_fronts")
    if not panels:
        return
    fig, axes = panel_grid(len(panels), width=3.8, height=3.2)
    colors = plt.get_cmap("tab10")
    for ax, panel in zip(axes, panels):
        for i, run in enumerate(panel["runs"]):
            points = sorted(run["points"])
            color = colors(i % 10)
            ax.plot([p[0] for p in points], [p[1] for p in points], "o-", color=color,
                    markersize=2.5, linewidth=0.8, alpha=0.8, label="seed %d" % run["seed"])
            if run["final"] is not None:
                ax.plot(run["final"][0], run["final"][1], "*", color=color, markersize=10,
                        markeredgecolor="black", markeredgewidth=0.5, zorder=4)
        if panel.get("threshold") is not None:
            ax.axvline(panel["threshold"], color=REFERENCE, linestyle=":", linewidth=1)
        ax.set_title(panel["title"])
        ax.set_xlabel("Predicted discrepancy (m)")
        ax.set_ylabel("F_self: self-model distance (m)")
        if len(panel["runs"]) <= 10:
            ax.legend(loc="lower right", frameon=False, fontsize=7)
    fig.suptitle("T-Resilience's final Pareto fronts (star: final choice; dotted: threshold)",
                 y=1.0)
    fig.tight_layout()
    save(fig, directory, "pareto_fronts")


def trials_to_quality(directory):
    panels = load(directory, "trials_to_quality")
    if not panels:
        return
    fig, axes = panel_grid(len(panels), width=4.0, height=3.3)
    # One colour per algorithm in every panel, and one legend for the figure: eight curves
    # leave no room inside a panel.
    labels = []
    for panel in panels:
        labels += [line["label"] for line in panel["lines"] if line["label"] not in labels]
    tab10 = plt.get_cmap("tab10").colors
    others = itertools.cycle(tab10[:3] + tab10[4:])  # tab10's red is too near T-Resilience's
    colors = {label: TRESILIENCE if label == "T-Resilience" else next(others)
              for label in labels}
    for ax, panel in zip(axes, panels):
        for line in panel["lines"]:
            trials = list(range(1, len(line["median"]) + 1))
            paper = line["label"] == "T-Resilience"
            color = colors[line["label"]]
            ax.plot(trials, line["median"], "-", color=color, linewidth=2.2 if paper else 1.1,
                    label=line["label"], zorder=3 if paper else 2)
            ax.fill_between(trials, line["q1"], line["q3"], color=color,
                            alpha=0.15 if paper else 0.06, linewidth=0)
        runs = [line["runs"] for line in panel["lines"]]
        count = str(min(runs)) if min(runs) == max(runs) else "%d-%d" % (min(runs), max(runs))
        ax.set_title("%s, %s runs each" % (panel["title"], count), fontsize=9)
        ax.set_xlabel("Robot trials used")
        ax.set_ylabel("Ground truth of the best measured (m)")
        ax.set_xlim(1, len(panel["lines"][0]["median"]))
    fig.suptitle("Ground truth of the best measured controller against robot trials "
                 "(median; band: quartiles)", y=1.0)
    fig.tight_layout()
    figure_legend(fig, axes, columns=4)
    save(fig, directory, "trials_to_quality")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: python3 plot.py FIGURES_DIR")
    directory = sys.argv[1]
    for draw in (fig9_trajectories, fig10_distances, fig11_predefined, fig12_time,
                 pareto_fronts, trials_to_quality):
        draw(directory)


if __name__ == "__main__":
    main()
