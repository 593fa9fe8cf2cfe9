"""Rich text for each panel, built from a :class:`~physio_dsl.walkthrough.runner.SessionRunner`.

Pure functions of (runner, width, height): no Textual here, so the panels stay thin and
resizing only means calling these again. Styles are bold/dim/reverse only, so every panel
reads the same on dark and light themes and under ``NO_COLOR``.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence

from rich.text import Text

from physio_dsl.loader.preview import BUILTIN_POLICY_WORDS
from physio_dsl.session.views import Instruction
from physio_dsl.session.wording import borg_label
from physio_dsl.walkthrough.runner import AgentView, SessionRunner

__all__ = [
    "progress_text",
    "robot_text",
    "patient_text",
    "agent_text",
    "agent_titles",
    "patient_titles",
    "charts_text",
    "sparkline",
]

_BLOCKS = "▁▂▃▄▅▆▇█"
_SHORT = {"abduction": "abd", "flexion": "flex", "rotation": "rot"}


def short_name(exercise_id: str) -> str:
    """A few letters for an exercise id on a narrow screen: the paper's three by hand, any
    other catalogue id by its words' initials ("bent_over_row" → "bor") or its first four
    letters when it is one word ("pendulum" → "pend")."""
    if exercise_id in _SHORT:
        return _SHORT[exercise_id]
    words = [w for w in exercise_id.split("_") if w]
    return "".join(w[0] for w in words) if len(words) > 1 else exercise_id[:4]


def sparkline(values: Sequence[float], top: float, n: int, per_block: int, cell: int = 1) -> str:
    """One block character per value scaled to ``top``, ``·`` for sets still to come.

    A space separates blocks of ``per_block`` sets so the eye finds the block structure.
    """
    cells = []
    for i in range(n):
        if i and per_block and i % per_block == 0:
            cells.append(" ")
        if i < len(values):
            frac = 0.0 if top <= 0 else min(max(values[i] / top, 0.0), 1.0)
            cells.append(
                _BLOCKS[min(int(frac * (len(_BLOCKS) - 1) + 0.5), len(_BLOCKS) - 1)] * cell
            )
        else:
            cells.append("·" * cell)
    return "".join(cells)


def _structure(runner: SessionRunner, names: str) -> Text:
    """The phase → block → set line; ``names`` is "long", "short" or "none" (markers only)."""
    t = runner.set_number - 1
    out = Text(no_wrap=True, overflow="ellipsis")
    last_phase = 0
    for s, slot in enumerate(runner.layout()):
        if slot.phase != last_phase:
            if last_phase:
                out.append("  │  " if names != "none" else " │ ", style="dim")
            head = f"Phase {slot.phase} {slot.mode}" if names == "long" else f"P{slot.phase}"
            out.append(
                head if names == "none" else f"{head}{'' if names == 'long' else ' ' + slot.mode}",
                style="bold",
            )
            last_phase = slot.phase
        if slot.set_in_block == 1:
            if names == "long":
                out.append(f" {slot.exercise} ")
            elif names == "short":
                out.append(f" {short_name(slot.exercise)} ")
            else:
                out.append(" ")
        if s < t:
            out.append("●")
        elif s == t:
            out.append("◉", style="bold reverse")
        else:
            out.append("○", style="dim")
    return out


def progress_text(runner: SessionRunner, width: int) -> Text:
    """The session structure, phase → block → set, with the current set marked."""
    for names in ("long", "short", "none"):
        line = _structure(runner, names)
        if line.cell_len <= width:
            break
    out = Text(no_wrap=True, overflow="ellipsis")
    out.append_text(line)
    out.append("\n")
    ins = runner.instruction
    if ins is None:
        out.append(f"Session complete: {runner.n_sets}/{runner.n_sets} sets", style="bold")
        out.append(f" · total reward {runner.total_reward:.2f} / {runner.n_sets}")
    else:
        out.append(f"Set {ins.set_number}/{ins.n_sets}", style="bold")
        out.append(
            f" · phase {ins.phase} {ins.mode} · block {ins.block}/{ins.n_blocks} {ins.exercise}"
            f" · set {ins.set_in_block}/{ins.sets_per_block} · goal {ins.goal_reps} reps"
        )
    return out


def _wrap(text: str, width: int, style: str = "", indent: str = "") -> list[Text]:
    """``text`` wrapped to ``width`` cells as styled lines (continuations get ``indent``)."""
    lines = textwrap.wrap(text, max(width, 8), subsequent_indent=indent) or [""]
    return [Text(line, style=style) for line in lines]


def _fit(items: list[tuple[int, list[Text]]], height: int) -> Text:
    """Join items in order, first dropping the least important (highest number) to fit."""
    kept = list(items)
    while len(kept) > 1 and sum(len(lines) for _, lines in kept) > height:
        worst = max(range(len(kept)), key=lambda i: (kept[i][0], i))
        kept.pop(worst)
    out = Text("\n").join(line for _, lines in kept for line in lines)
    # Cut over-long lines rather than let them wrap, so the height we fitted is the height shown.
    out.no_wrap = True
    out.overflow = "ellipsis"
    return out


def _labelled(label: str, text: str, width: int, style: str = "") -> list[Text]:
    lines = _wrap(f"{label}{text}", width, style, indent=" " * len(label))
    lines[0].stylize("dim", 0, len(label))
    if style:
        lines[0].stylize(style, len(label))
    return lines


def robot_text(runner: SessionRunner, width: int, height: int, frame: int) -> Text:
    """What the robot says, shows on its screen and demonstrates for the next set."""
    ins = runner.instruction
    if ins is None:
        return _fit(
            [
                (0, [Text("Session complete.", style="bold")]),
                (
                    0,
                    _wrap(
                        f"{runner.n_sets} sets, total reward {runner.total_reward:.2f} "
                        f"of {runner.n_sets}.",
                        width,
                    ),
                ),
                (
                    1,
                    [
                        Text("r  restart with a new seed"),
                        Text("e  export the session log"),
                        Text("q  quit"),
                    ],
                ),
            ],
            height,
        )
    art = ins.frames[frame % len(ins.frames)]
    screen = _wrap(ins.caption, width - 17) + _wrap(f"({ins.view}, {ins.prop})", width - 17, "dim")
    if len(screen) > len(art):
        screen = screen[: len(art)]
        screen[-1].append("…")
    if width >= 34:
        # The robot's screen: the still animation with its caption beside it.
        rows = []
        for i, line in enumerate(art):
            row = Text(line.ljust(17))
            if i < len(screen):
                row.append_text(screen[i])
            rows.append(row)
        picture = [(2, rows)]
    else:
        picture = [(4, [Text(line) for line in art]), (3, _wrap(ins.caption, width))]
    action = [Text(ins.action_string, style="bold")]
    if ins.source == "wizard":
        action[0].append(" (wizard)", style="dim")
    limits = []
    if ins.shield is not None:
        # The policy asked for something else: say what, and which limit changed it.
        what = "skipped" if ins.skipped else f"{ins.instructed_reps}"
        limits = [
            (
                1,
                _labelled(
                    "Limit ", f"asked {ins.requested_reps} → {what} ({ins.shield})", width, "yellow"
                ),
            )
        ]
    return _fit(
        [
            (0, _labelled("Says ", f"“{ins.spoken}”", width, "bold")),
            *picture,
            (3, _labelled("Arm  ", ins.demonstration, width)),
            (1, action),
            *limits,
        ],
        height,
    )


def patient_titles(runner: SessionRunner) -> tuple[str, str]:
    """The patient panel's border title (who) and subtitle (the hidden baseline)."""
    p = runner.patient
    title = f"Patient · {p.title or p.id}"
    if not runner.baseline_revealed:
        return title, "baseline hidden · b"
    last = runner.last
    parts = (
        [f"baseline set {last.outcome.set_number}: {last.outcome.baseline_reps}"] if last else []
    )
    nxt = runner.current_baseline()
    if nxt is not None:
        parts.append(f"next: {nxt}")
    return title, " · ".join(parts) or "baseline"


def patient_text(runner: SessionRunner, width: int, height: int) -> Text:
    """What the patient did and said in the last set."""
    last = runner.last
    if last is None:
        return _fit(
            [
                (0, [Text("Waiting for set 1.")]),
                (
                    1,
                    _wrap(
                        f"Daily pattern: {runner.pattern.title or runner.pattern.id}", width, "dim"
                    ),
                ),
            ],
            height,
        )
    o, r = last.outcome, last.reply
    did = Text(f"Set {o.set_number}: ")
    did.append(f"did {r.achieved_reps} of {o.instructed_reps} reps", style="bold")
    if r.source == "role-play":
        did.append(" (role-play)", style="dim")
    pe = Text(f"PE {r.pe_score:.1f}/10 ", style="bold")
    pe.append(f"· {r.pe_label}")
    items: list[tuple[int, list[Text]]] = [(0, [did])]
    seen = last.perceived
    if seen is not None:
        # What the robot perceived, under the truth; bold when it differs from the truth.
        off = seen.observed_reps != seen.achieved_reps
        items.append((1, _wrap(seen.reps_text, width, "bold" if off else "dim")))
    items.append((0, [pe]))
    if seen is not None and seen.pe_text is not None:
        off = not seen.understood or seen.reported_pe != seen.true_pe
        items.append((1, _wrap(seen.pe_text, width, "bold" if off else "dim")))
    if r.asked:
        items.append((2, _labelled("Robot: ", f"“{r.question}”", width)))
        items.append((1, _labelled("Patient: ", f"“{r.answer}”", width, "italic")))
        if o.pain in ("mentioned", "strong"):
            # Pain is read apart from the score; the plan's stop_if_pain acts on it.
            items.append((1, _labelled("Pain: ", f"{o.pain} (heard in the answer)", width, "red")))
    else:
        items.append((2, _wrap(_next_question(runner, o.set_number), width, "dim")))
    return _fit(items, height)


def _next_question(runner: SessionRunner, done: int) -> str:
    """When the robot asks about exertion next, after ``done`` sets (the plan's feedback)."""
    slots = runner.layout()
    if not any(slot.asks_pe for slot in slots):
        return "This plan never asks about exertion."
    nxt = next((slot for slot in slots[done:] if slot.asks_pe), None)
    if nxt is None:
        return "The robot does not ask about exertion again this session."
    if nxt.set_in_block == runner.sets_per_block:
        return "The robot asks after the block's last set."
    return f"The robot asks next after set {nxt.set_number}."


def _pct(a: float) -> str:
    return f"{a * 100:+.0f}%".replace("+0%", "0%")


def _values_or_onehot(agent: AgentView) -> tuple[list[float], str]:
    if agent.values is not None and len(agent.values) == len(agent.actions):
        return list(agent.values), agent.values_kind or "value"
    return [1.0 if i == agent.chosen else 0.0 for i in range(len(agent.actions))], "chosen"


def agent_titles(runner: SessionRunner, research: bool = False) -> tuple[str, str]:
    """The agent panel's border title and subtitle: in the clinical view the policy and the
    key for the research view; in the research view the policy, its state code and the
    total reward."""
    if not research:
        return f"Robot's choice · {runner.policy.name}", "d: research view"
    agent = runner.agent
    state = f" · state {agent.state}" if agent is not None else ""
    return (
        f"Agent · {runner.policy.name}{state}",
        f"total reward {runner.total_reward:.2f} / {len(runner.sets)} sets",
    )


def _asks_words(ins: Instruction) -> str:
    """The next instruction against the set's goal, in a clinician's words."""
    if ins.skipped:
        return f"Skips this set: a safety limit ({ins.shield}) ended it."
    reps, goal = ins.instructed_reps, ins.goal_reps
    if reps == goal:
        text = f"Asks for the goal, {reps} reps."
    else:
        side = "below" if reps < goal else "above"
        text = (
            f"Asks for {reps} reps, {abs(reps - goal) * 100 / goal:.0f}% {side} the goal of {goal}."
        )
    if ins.shield is not None and ins.requested_reps != reps:
        text += f" The policy chose {ins.requested_reps}; a safety limit changed it."
    return text


def _known_words(runner: SessionRunner) -> str:
    """What the robot has to go on: the reps it counted and the exertion it heard last."""
    last = runner.last
    if last is None:
        return "Nothing to go on yet: this is the first set."
    o, seen = last.outcome, last.perceived
    if o.instructed_reps == 0:
        return f"Set {o.set_number} was skipped."
    counted = seen.observed_reps if seen is not None else o.achieved_reps
    text = f"Set {o.set_number}: counted {counted} of {o.instructed_reps} reps"
    if not last.reply.asked:
        return text + "; exertion not asked."
    heard = seen.reported_pe if seen is not None else o.pe_score
    if heard is None:
        return text + "; the exertion answer was not understood."
    return text + f"; exertion reported {heard:.1f} ({borg_label(heard)})."


def _chooses_words(runner: SessionRunner) -> str:
    """How the policy chooses, as ``physio show`` describes it."""
    name = runner.policy.name
    if name in BUILTIN_POLICY_WORDS:
        return f"How it chooses: {BUILTIN_POLICY_WORDS[name]}."
    return (
        "How it chooses: a learned policy; its training picked what to ask for after each "
        "kind of set."
    )


def _clinical_agent_text(runner: SessionRunner, width: int, height: int) -> Text:
    """The clinical view: what the robot asks for next and why, without state codes,
    action values or reward terms (the research view, ``d``, has them).

    The sentences come most important first, so a short panel shows as many lines as fit
    and marks a cut sentence with ``…``.
    """
    ins = runner.instruction
    if ins is None:
        sentences = [("Session complete: nothing left to choose.", "bold")]
    else:
        sentences = [(_asks_words(ins), "bold")]
    sentences.append((_known_words(runner), ""))
    sentences.append((_chooses_words(runner), "dim"))
    agent = runner.agent
    if agent is not None and agent.note is not None:
        sentences.append((agent.note, "dim"))
    last = runner.last
    if last is not None:
        o, best = last.outcome, runner.bundle.reward.clip[1]
        sentences.append(
            (f"Set {o.set_number} scored {o.reward:.2f} of a possible {best:g}.", "dim")
        )
    wrapped = [_wrap(text, width, style) for text, style in sentences]
    lines = [line for sentence in wrapped for line in sentence]
    ends = {sum(map(len, wrapped[: i + 1])) for i in range(len(wrapped))}
    if len(lines) > height:
        lines = lines[:height]
        if height not in ends:  # the last line shown is not the end of its sentence
            cut = lines[-1]
            lines[-1] = Text(cut.plain[: max(width - 2, 1)].rstrip() + " …", style=cut.style)
    out = Text("\n").join(lines)
    out.no_wrap = True
    out.overflow = "ellipsis"
    return out


def agent_text(runner: SessionRunner, width: int, height: int, research: bool = False) -> Text:
    """The agent panel: the clinical view (what it asks for and why), or with ``research``
    the state features, the chosen action, every action's value and the last reward."""
    if not research:
        return _clinical_agent_text(runner, width, height)
    items: list[tuple[int, list[Text]]] = []
    agent = runner.agent
    ins = runner.instruction
    if agent is not None and ins is not None:
        items.append((2, _wrap(" · ".join(f.label for f in agent.features), width)))
        choice = Text("chooses ", style="dim")
        choice.append(
            f"{_pct(agent.actions[agent.chosen])} of goal = {ins.instructed_reps} reps",
            style="bold",
        )
        items.append((0, [choice]))
        if agent.note is not None:
            items.append((1, _wrap(agent.note, width, style="dim")))
        values, kind = _values_or_onehot(agent)
        lo, hi = min(values), max(values)
        span = hi - lo if hi > lo else 1.0
        reward_lines = 1 if runner.last is not None else 0
        if height - 2 - reward_lines >= len(values) + 1:
            bar_w = max(4, width - 14)
            rows = [Text(f"{kind} per action", style="dim")]
            for i, (a, v) in enumerate(zip(agent.actions, values, strict=True)):
                chosen = i == agent.chosen
                n = int(round((v - lo) / span * bar_w))
                row = Text(f"{'▶' if chosen else ' '}{_pct(a):>5} ", style="bold" if chosen else "")
                row.append("█" * n + " " * (bar_w - n), style="bold" if chosen else "")
                if kind != "chosen":
                    row.append(f" {v:5.2f}", style="dim")
                rows.append(row)
            items.append((1, rows))
        else:
            # One cell per action; the chosen one in reverse video (visible without colour).
            row = Text(f"{_pct(agent.actions[0])} ", style="dim")
            for i, v in enumerate(values):
                cell = _BLOCKS[int(round((v - lo) / span * (len(_BLOCKS) - 1)))]
                row.append(cell, style="reverse" if i == agent.chosen else "")
            row.append(f" {_pct(agent.actions[-1])}", style="dim")
            if width - len(row) > len(kind) + 1:
                row.append(f" {kind}", style="dim")
            items.append((1, [row]))
    last = runner.last
    if last is not None:
        o = last.outcome
        weights = runner.term_weights
        terms = " + ".join(f"{weights.get(n, 1.0):g}×{n} {v:.2f}" for n, v in o.terms.items())
        head = f"reward set {o.set_number} {o.reward:+.2f} = "
        lines = _wrap(head + terms, width, indent="  ")
        lines[0].stylize("bold", len("reward set  ") + len(str(o.set_number)) - 1, len(head))
        items.append((1, lines))
    return _fit(items, height)


def charts_text(runner: SessionRunner, width: int) -> Text:
    """Per-set history: instructed vs baseline reps, PE and the cumulative reward."""
    h = runner.history()
    n = runner.n_sets
    per = runner.sets_per_block
    # Two cells per set when the terminal is wide enough for them and the labels.
    cell = 2 if width >= 20 + 2 * n + n // max(per, 1) else 1
    top = float(max([*h.goal, *h.instructed, *h.baseline, 1]))
    rows: list[tuple[str, str, str]] = [
        (
            "instructed",
            sparkline(h.instructed, top, n, per, cell),
            f"{h.instructed[-1]}" if h.instructed else "",
        ),
    ]
    if runner.baseline_revealed:
        rows.append(
            (
                "baseline",
                sparkline(h.baseline, top, n, per, cell),
                f"{h.baseline[-1]}" if h.baseline else "",
            )
        )
    else:
        rows.append(("baseline", "hidden (b reveals)", ""))
    rows.append(("PE", sparkline(h.pe, 10.0, n, per, cell), f"{h.pe[-1]:.1f}" if h.pe else ""))
    cum = [max(c, 0.0) for c in h.cumulative_reward]
    rows.append(
        (
            "reward Σ",
            sparkline(cum, float(n), n, per, cell),
            f"{h.cumulative_reward[-1]:.2f}" if h.cumulative_reward else "",
        )
    )
    out = Text()
    for i, (label, line, last) in enumerate(rows):
        out.append(f"{label:<11}", style="dim")
        out.append(line)
        out.append(f" {last}")
        if i < len(rows) - 1:
            out.append("\n")
    return out
