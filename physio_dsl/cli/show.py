"""``physio show``: a plan's session as a clinician reads it, before anything is simulated.

The view (text, Markdown or JSON) is the command's output and goes to stdout, so it can be
saved or piped; problems go to stderr exactly as ``physio validate`` prints them (exit 1).
Nothing here imports a numerical package.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..loader.documents import display_path
from ..loader.library import LIBRARY_FOLDER
from ..loader.preview import PlanPreview, plural, preview_plan
from ..loader.shipped import PACKAGE_PARENT
from ..loader.validate import validate_paths
from .console import error, finish, print_json
from .validate import report_json

__all__ = ["show", "render_text", "render_markdown"]


def _phase_words(view: PlanPreview) -> str:
    return f"{view.phases[0]}, then {view.phases[1]}"


def _header_lines(view: PlanPreview) -> list[str]:
    return [
        f"ability {view.ability}, {view.side_words}; phases {_phase_words(view)}; blocks "
        f"{', '.join(view.blocks)} in each phase; {plural(view.sets_per_block, 'set')} per block: "
        f"{view.n_sets} sets",
        _question_words(view),
        view.rest_words,
    ]


def _question_words(view: PlanPreview) -> str:
    """When and how the robot asks about exertion: every wording the session may use."""
    if view.feedback == "never":
        return "The robot never asks about exertion."
    asked = "; ".join(f'"{q}"' for q in view.questions)
    return (
        f"The robot asks about exertion {view.feedback_words}, in one of these words (one "
        f"per block): {asked}. The answer is read as a Borg CR10 score, 0-10."
    )


def _set_table(view: PlanPreview) -> tuple[list[str], list[list[str]]]:
    head = [
        "set",
        "phase",
        "block",
        "exercise",
        "mode",
        "set in block",
        "rest before (s)",
        "goal reps",
        "exertion question",
    ]
    # A clinician reads the exercise's title; the id stays in --json and under Exercises.
    titles = {e.id: e.title or e.id for e in view.exercises}
    rows = [
        [
            str(r.set),
            str(r.phase),
            str(r.block),
            titles.get(r.exercise, r.exercise),
            r.mode,
            f"{r.set_in_block} of {r.sets_in_block}",
            str(r.rest_before) if r.rest_before else "",
            str(r.goal_reps),
            "yes" if r.asks_exertion else "",
        ]
        for r in view.sets
    ]
    return head, rows


_SENSOR_WORDS = {"upper_arm": "upper-arm IMU", "wrist": "wrist IMU"}
_COUNTING_WORDS = {"peaks": "peaks of the rotation angle", "revolutions": "turns of the circle"}


def _exercise_lines(view: PlanPreview) -> list[tuple[str, list[str]]]:
    """(heading, detail lines) of each exercise of the plan."""
    out = []
    for e in view.exercises:
        rom = f"; a full repetition covers {e.rom[0]:g}-{e.rom[1]:g}°" if e.rom else ""
        out.append(
            (
                f"{e.id}: {e.title or e.id} (catalogue {e.catalogue}, {e.file})",
                [
                    f'the robot says "{e.name}" and demonstrates: {e.demonstration}',
                    f"on screen: the {e.animation} animation; counted from the "
                    f"{_SENSOR_WORDS.get(e.sensor, e.sensor)} "
                    f"({_COUNTING_WORDS.get(e.counting, e.counting)}){rom}",
                ],
            )
        )
    return out


def _episodes_words(view: PlanPreview) -> str:
    cells = view.cells
    return (
        f"{plural(view.episodes, 'simulated session')} per patient and daily pattern "
        f"({len(view.patients)} x {len(view.patterns)} = {plural(cells, 'combination')}, "
        f"{cells * view.episodes:,} sessions per policy); seed {view.seed}"
    )


def _noise_words(view: PlanPreview) -> str:
    if view.noise_sd is None:
        return "each patient's own (noise_sd in the profile)"
    return f"{view.noise_sd:g} reps for every patient (evaluate.noise_sd)"


def _library_words(view: PlanPreview) -> str:
    """Where patient and pattern ids are looked up, physio's own profiles named as such."""
    if not view.libraries:
        return "none (every patient and pattern is named by its file)"
    shipped = display_path(PACKAGE_PARENT / LIBRARY_FOLDER)
    folders = [f"physio's own ({f})" if f == shipped else f for f in view.libraries]
    return "ids are looked up in " + ", then ".join(folders)


def _reward_words(view: PlanPreview) -> str:
    if view.reward_file:
        return f"{view.reward} ({view.reward_file})"
    if view.reward == "paper_eq2":
        return "paper_eq2 (the paper's Eq. 2, the default)"
    return view.reward


def _policy_words(view: PlanPreview) -> list[tuple[str, str]]:
    out = []
    for p in view.policies:
        if p.kind == "built-in":
            out.append((p.name, f"built-in: {p.description}"))
        else:
            out.append(
                (
                    p.name,
                    f"learned ({p.algorithm}, {p.file}; trained on first use): {p.description}",
                )
            )
    return out


def _aligned(head: list[str], rows: list[list[str]], right: set[int]) -> list[str]:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]

    def line(cells: list[str]) -> str:
        parts = [
            c.rjust(w) if i in right else c.ljust(w)
            for i, (c, w) in enumerate(zip(cells, widths, strict=True))
        ]
        return "  ".join(parts).rstrip()

    return [line(head), *(line(r) for r in rows)]


def render_text(view: PlanPreview) -> str:
    """The plain-text view (the default)."""
    title = f"Plan {view.name}" + (f": {view.title}" if view.title else "")
    out = [f"{title} ({view.file})"]
    if view.description:
        out.append(f"  {view.description}")
    out += [f"  {line}" for line in _header_lines(view)]
    out += ["", "Sets"]
    head, rows = _set_table(view)
    out += [f"  {line}" for line in _aligned(head, rows, {0, 1, 2, 6, 7})]
    out += ["", "Exercises"]
    for heading, details in _exercise_lines(view):
        out += [f"  {heading}", *(f"    {d}" for d in details)]
    out += ["", "Safety limits"]
    out += [f"  - {w}" for w in view.safety_words]
    if view.notes:
        out += ["", "Notes"]
        out += [f"  - {n}" for n in view.notes]
    out += ["", "Evaluated with (physio run)"]
    out.append(f"  Patients ({len(view.patients)}):")
    for p in view.patients:
        out.append(f"    {p.id}: {p.tolerance} tolerance, noise sd {p.noise_sd:g} reps ({p.file})")
    out.append(f"  Daily patterns ({len(view.patterns)}):")
    for p in view.patterns:
        out.append(f"    {p.id}: {p.title or p.id} ({p.file})")
    out.append(f"  Patient library: {_library_words(view)}")
    out.append(f"  Policies ({len(view.policies)}):")
    for name, words in _policy_words(view):
        out.append(f"    {name}: {words}")
    out.append(f"  Reward: {_reward_words(view)}")
    out.append(f"  Episodes: {_episodes_words(view)}")
    out.append(f"  Baseline noise: {_noise_words(view)}")
    out.append(f"  Perception: {view.perception}")
    return "\n".join(out) + "\n"


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _md_table(head: list[str], rows: list[list[str]], right: set[int]) -> list[str]:
    align = ["---:" if i in right else "---" for i in range(len(head))]
    return [
        "| " + " | ".join(head) + " |",
        "|" + "|".join(align) + "|",
        *("| " + " | ".join(_md_cell(c) for c in r) + " |" for r in rows),
    ]


def render_markdown(view: PlanPreview) -> str:
    """The Markdown view (``--markdown``)."""
    title = f"# Plan `{view.name}`" + (f": {_md_cell(view.title)}" if view.title else "")
    out = [title, "", f"File: `{view.file}`", ""]
    if view.description:
        out += [view.description, ""]
    out += [f"- {line}" for line in _header_lines(view)]
    head, rows = _set_table(view)
    out += ["", "## Sets", "", *_md_table(head, rows, {0, 1, 2, 6, 7})]
    out += ["", "## Exercises", ""]
    for heading, details in _exercise_lines(view):
        out += [f"- {heading}", *(f"  - {d}" for d in details)]
    out += ["", "## Safety limits", "", *(f"- {w}" for w in view.safety_words)]
    if view.notes:
        out += ["", "## Notes", "", *(f"- {n}" for n in view.notes)]
    out += ["", "## Evaluated with (`physio run`)", "", "### Patients", ""]
    out += _md_table(
        ["id", "title", "tolerance", "noise sd (reps)", "file"],
        [
            [p.id, p.title, p.tolerance or "", f"{p.noise_sd:g}", f"`{p.file}`"]
            for p in view.patients
        ],
        {3},
    )
    out += ["", "### Daily patterns", ""]
    out += _md_table(
        ["id", "title", "what the day looks like", "file"],
        [[p.id, p.title, p.description, f"`{p.file}`"] for p in view.patterns],
        set(),
    )
    out += ["", "### Policies", ""]
    out += _md_table(
        ["policy", "kind", "what it does", "file"],
        [
            [
                p.name,
                p.kind if p.kind == "built-in" else f"learned ({p.algorithm})",
                p.description,
                f"`{p.file}`" if p.file else "",
            ]
            for p in view.policies
        ],
        set(),
    )
    out += [
        "",
        f"- Patient library: {_library_words(view)}",
        f"- Reward: {_reward_words(view)}",
        f"- Episodes: {_episodes_words(view)}",
        f"- Baseline noise: {_noise_words(view)}",
        f"- Perception: {view.perception}",
    ]
    return "\n".join(out) + "\n"


def show(plan: Path, json_out: bool, markdown: bool) -> None:
    """Print the plan's view; its problems, as ``physio validate`` prints them (with
    ``--json`` also its JSON report on stdout), exit 1."""
    if json_out and markdown:
        error("choose one of --json and --markdown")
        finish(2)
    if plan.is_dir():
        error(f"'{plan}' is a folder; give one plan file (physio validate checks folders)")
        finish(2)
    report = validate_paths([plan])
    if not report.ok:
        for problem in report.problems:
            print(problem.format(), file=sys.stderr)
        if json_out:  # the document physio validate --json prints
            print_json(report_json(report))
        finish(1)
    view = preview_plan(plan)
    if json_out:
        print_json(view.to_json())
        return
    sys.stdout.write(render_markdown(view) if markdown else render_text(view))
    sys.stdout.flush()
