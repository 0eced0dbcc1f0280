"""A picture of a scene graph: one panel per floor, rooms at their places in the plan, doors
as lines between rooms, and each room's places, receptacles and items around it.

Coordinates are the locations' grid cells, which every source has. Needs matplotlib (the
`draw` extra)."""

from __future__ import annotations

from pathlib import Path
from statistics import mean

from tgc.errors import TgcError
from tgc.scenes.model import SceneGraph


def draw_scene(scene: SceneGraph, out: Path) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise TgcError("drawing needs matplotlib", hint="pip install 'tgc[draw]' (or pip install matplotlib)") from None

    cell = {loc: scene.attrs(loc)["cell"] for loc in scene.of_kind("location")}

    def where(node: str) -> tuple[float, float]:
        kind = scene.attrs(node)["kind"]
        if kind == "location":
            return cell[node]
        if kind == "place":
            return cell[scene.attrs(node)["center"]]
        if kind in ("receptacle", "item"):
            return cell[scene.parent(node)]
        points = [cell[loc] for place in scene.children(node) for loc in scene.children(place)]
        return (mean(p[0] for p in points), mean(p[1] for p in points)) if points else (0.0, 0.0)

    floors = scene.children(scene.name)
    fig, axes = plt.subplots(1, len(floors), figsize=(7 * len(floors), 7), squeeze=False)
    for ax, floor in zip(axes[0], floors):
        rooms = scene.children(floor)
        for a, b in scene.edges("connects"):
            if a < b and a in rooms and b in rooms:
                (x1, y1), (x2, y2) = where(a), where(b)
                ax.plot([x1, x2], [y1, y2], color="#888888", lw=2, zorder=1)
        for room in rooms:
            rx, ry = where(room)
            for place in scene.children(room):
                px, py = where(place)
                ax.plot([rx, px], [ry, py], color="#dddddd", lw=0.6, zorder=0)
                ax.scatter([px], [py], marker="s", s=14, color="#4c72b0", zorder=2)
                for loc in scene.children(place):
                    for thing in scene.children(loc):
                        tx, ty = where(thing)
                        is_receptacle = scene.attrs(thing)["kind"] == "receptacle"
                        ax.scatter(
                            [tx],
                            [ty],
                            marker="^" if is_receptacle else "o",
                            s=22 if is_receptacle else 10,
                            color="#dd8452" if is_receptacle else "#55a868",
                            zorder=3,
                        )
            ax.scatter([rx], [ry], s=320, color="#c44e52", alpha=0.85, zorder=4)
            ax.annotate(
                scene.attrs(room)["category"].replace("_", " "),
                (rx, ry),
                fontsize=7,
                ha="center",
                va="bottom",
                xytext=(0, 9),
                textcoords="offset points",
                zorder=5,
            )
        ax.set_title(f"{scene.name}: floor {scene.attrs(floor)['label']} ({len(rooms)} rooms)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.axis("off")
    handles = [
        plt.Line2D([], [], marker=m, ls="", color=c, label=label)
        for m, c, label in (
            ("o", "#c44e52", "room"),
            ("s", "#4c72b0", "place"),
            ("^", "#dd8452", "receptacle"),
            ("o", "#55a868", "item"),
        )
    ] + [plt.Line2D([], [], color="#888888", lw=2, label="door")]
    fig.legend(handles=handles, loc="lower center", ncol=5, frameon=False)
    counts = scene.counts()
    fig.suptitle(", ".join(f"{v} {k}s" for k, v in counts.items()))
    from tgc.report import save_figure

    save_figure(fig, out, dpi=110, bbox_inches="tight")
    plt.close(fig)
