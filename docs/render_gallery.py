"""Render the chart gallery (docs/gallery.md) from the shipped table.

Run:  python docs/render_gallery.py
"""

from __future__ import annotations

from pathlib import Path

from airbag_tables import open_tables
from airbag_tables.charts import data_chart

HERE = Path(__file__).resolve().parent

#: (file stem, S, k, burst_psi, caption)
CHARTS = [
    ("data_S13.3", 13.3, 0.0, 0.0, "Data chart at S = 13.3 (the RAE drop tests' 1000 lb load)"),
    ("data_S13.3_k0.25", 13.3, 0.25, 0.0, "The same loading, extensible fabric k = 0.25"),
    ("data_S13.3_b5", 13.3, 0.0, 5.0, "The same loading, a 5 psi bursting patch"),
    ("data_S5_k0.25_b5", 5.0, 0.25, 5.0, "A heavy loading, S = 5, k = 0.25, 5 psi patch"),
]


def main() -> None:
    tables = open_tables()
    lines = [
        "# Chart gallery",
        "",
        "Rendered by `python docs/render_gallery.py` from the shipped table "
        "(`airbag chart data --S ... --out FILE` draws any of them).",
        "",
    ]
    for stem, S, k, b, caption in CHARTS:
        path = HERE / "img" / f"{stem}.png"
        data_chart(tables, S, k, b, out=path)
        lines += [f"## {caption}", "", f"![{caption}](img/{path.name})", ""]
    (HERE / "gallery.md").write_text("\n".join(lines))


if __name__ == "__main__":
    main()
