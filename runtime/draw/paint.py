"""Painting a scene: as SVG text, or as a PNG through matplotlib's Agg canvas."""

from __future__ import annotations

import html
import io

from .scene import Group, Item, Rect, Scene, Text


def _n(v: float) -> str:
    return f"{v:.1f}"


def svg(scene: Scene) -> str:
    """The scene as SVG text; every group carries its name (data-block, data-from, ...) and a tooltip."""
    w, h = _n(scene.width), _n(scene.height)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" '
        f'font-family="Helvetica, Arial, sans-serif">',
        f"<title>{_x(scene.title)}</title>",
        f'<rect width="{w}" height="{h}" fill="#ffffff"/>',
    ]

    def emit(item: Item) -> None:
        if isinstance(item, Group):
            attrs = "".join(f' {k}="{_x(v)}"' for k, v in item.attrs.items())
            out.append(f'<g class="{item.kind}"{attrs}><title>{_x(item.tip)}</title>')
            for sub in item.items:
                emit(sub)
            out.append("</g>")
        elif isinstance(item, Rect):
            out.append(
                f'<rect x="{_n(item.x)}" y="{_n(item.y)}" width="{_n(item.w)}" height="{_n(item.h)}" '
                f'rx="{_n(item.radius)}" fill="{item.fill}" stroke="{item.stroke}" '
                f'stroke-width="{item.width}"/>'
            )
        elif isinstance(item, Text):
            style = (' font-weight="bold"' if item.bold else "") + (
                ' stroke="#ffffff" stroke-width="3" paint-order="stroke"' if item.halo else ""
            )
            out.append(
                f'<text x="{_n(item.x)}" y="{_n(item.y)}" font-size="{item.size}" fill="{item.color}" '
                f'text-anchor="{item.anchor}"{style}>{_x(item.text)}</text>'
            )
        else:
            d = f"M{_n(item.start[0])},{_n(item.start[1])}"
            for seg in item.segments:
                d += (" L" if len(seg) == 1 else " C") + " ".join(f"{_n(px)},{_n(py)}" for px, py in seg)
            paint = f'fill="{item.fill}"' if item.fill else 'fill="none"'
            dash = ' stroke-dasharray="5,3"' if item.dashed else ""
            out.append(
                f'<path d="{d}{" Z" if item.fill else ""}" {paint} stroke="{item.stroke}" '
                f'stroke-width="{item.width}"{dash}/>'
            )

    for item in scene.items:
        emit(item)
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _x(text: str) -> str:
    return html.escape(text, quote=True)


def png(scene: Scene) -> bytes:
    """Paint the scene with matplotlib's Agg canvas (no pyplot, no global backend switch)."""
    from matplotlib import patheffects
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyBboxPatch, PathPatch
    from matplotlib.path import Path as MPath

    px = 0.75  # points per pixel at 96 dpi
    fig = Figure(figsize=(scene.width / 96, scene.height / 96), dpi=96)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, scene.width)
    ax.set_ylim(scene.height, 0)
    ax.axis("off")
    order = iter(range(1, 1_000_000))  # paint in scene order, as the SVG does

    def paint(item: Item) -> None:
        if isinstance(item, Group):
            for sub in item.items:
                paint(sub)
        elif isinstance(item, Rect):
            style = f"round,pad=0,rounding_size={item.radius}" if item.radius else "square,pad=0"
            ax.add_patch(
                FancyBboxPatch(
                    (item.x, item.y),
                    item.w,
                    item.h,
                    boxstyle=style,
                    facecolor=item.fill,
                    edgecolor=item.stroke,
                    linewidth=item.width * px,
                    zorder=next(order),
                )
            )
        elif isinstance(item, Text):
            effects = [patheffects.withStroke(linewidth=3 * px, foreground="#ffffff")] if item.halo else None
            ax.text(
                item.x,
                item.y,
                item.text,
                fontsize=item.size * px,
                color=item.color,
                ha={"start": "left", "middle": "center", "end": "right"}[item.anchor],
                va="baseline",
                fontweight="bold" if item.bold else "normal",
                path_effects=effects,
                zorder=next(order),
            )
        else:
            verts, codes = [item.start], [MPath.MOVETO]
            for seg in item.segments:
                verts.extend(seg)
                codes.extend([MPath.LINETO] if len(seg) == 1 else [MPath.CURVE4] * 3)
            if item.fill:
                verts.append(item.start)
                codes.append(MPath.CLOSEPOLY)
            ax.add_patch(
                PathPatch(
                    MPath(verts, codes),
                    facecolor=item.fill or "none",
                    edgecolor=item.stroke,
                    linewidth=item.width * px,
                    linestyle=(0, (5, 3)) if item.dashed else "solid",
                    zorder=next(order),
                )
            )

    for item in scene.items:
        paint(item)
    # big diagrams at 1x, small ones sharper: keeps the file of a 60-block graph moderate
    dpi = 96 * min(2.0, max(1.0, 3000 / max(scene.width, scene.height)))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, facecolor="#ffffff", metadata={"Software": None})
    return buf.getvalue()
