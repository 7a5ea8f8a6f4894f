"""Paper Fig. 14 for Table 6: each variant's planned route and footsteps on both courses.

Run: python experiments/table6_figure.py   (writes experiments/reports/table6/routes.png)
"""

from __future__ import annotations

from pathlib import Path

from roughdog.control.walk.config import WalkConfig
from roughdog.experiments.plots import plot_previews
from roughdog.planning.footstep_cost import load_weights
from roughdog.planning.preview import preview_crossing
from roughdog.terrain.courses import CourseSpec, load_course

HERE = Path(__file__).resolve().parent
COURSES = {
    "train (8.0 cm, A0)": CourseSpec("rocks", 8.0, 0, "A"),
    "test (11.7 cm, B0)": CourseSpec("rocks", 11.7, 0, "B"),
}
VARIANTS = ("hal", "footstep-only", "route-only", "hand-set", "uniform")


def main() -> None:
    panels = {}
    for variant in VARIANTS:
        weights = load_weights(HERE / "costs" / f"{variant}.json")
        for name, spec in COURSES.items():
            course = load_course(spec)
            panels[(variant, name)] = (
                course,
                preview_crossing(course, weights, config=WalkConfig().footstep_config()),
            )
    out = HERE / "reports" / "table6" / "routes.png"
    plot_previews(panels, out)
    print(f"wrote {out.relative_to(HERE.parent)}")


if __name__ == "__main__":
    main()
