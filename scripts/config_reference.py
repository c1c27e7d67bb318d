"""Writes docs/configuration.md from the config models themselves, so the reference cannot drift
from what the code validates: every field, its type, the range it takes, what it means.

    .venv/bin/python scripts/config_reference.py            # rewrite docs/configuration.md
    .venv/bin/python scripts/config_reference.py --check    # exit 1 if the file is stale (tests do)
"""

from __future__ import annotations

import re
import sys
import typing
from pathlib import Path

import annotated_types as at
from pydantic import BaseModel

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "configuration.md"

INTRO = """# Configuration reference

Every config is a YAML file under `tune_configs/`, validated before Ray starts; a mistake is one
line naming the field and what it allows, and exit code 2 (`rllib-office: error: ...`). A file
may start with `extends: OTHER.yaml` and restate only what differs; `--set a.b=VALUE` overrides
any field from the command line (VALUE is read as YAML: `--set grid.seed=[0,1,2]`).

Generated from the pydantic models by `.venv/bin/python scripts/config_reference.py`
(`--check` says whether this page is current). "finite": NaN and infinity are refused.

Where a dataset lives: a `dataset:` that names a shipped dataset config (`smoke`, `quickstart`,
`paper`) is the folder `offline_data/NAME` at the repository root (or `$RLLIB_OFFICE_DATA/NAME`);
anything with a `/` is a folder path. A sweep makes a missing named dataset first, and says so;
`rllib-office train` names the command that makes it (`rllib-office dataset generate NAME`).
"""

COMMENTED = {  # section -> shipped YAMLs whose `field: value  # comment` lines explain fields
    "Experiments": ["experiments/sac_protocol", "experiments/online_sac", "experiments/pretrain_sac",
                    "experiments/offline_online_sac", "experiments/dagger_sac",
                    "experiments/reverse_dagger_sac"],
    "Sweeps": ["sweeps/paper_figure", "sweeps/pretrain_ablation", "sweeps/quickstart"],
    "Datasets": ["datasets/paper"],
    "Scenarios": ["scenarios/officelearn-2021", "scenarios/paper"],
    "Planning models": ["planning/planning_model"],
}  # fmt: skip
LINE = re.compile(r"^\s*-?\s*(\w+):[^#]*#\s*(.+)$")


def yaml_comments(section: str) -> dict[str, str]:
    """field -> the comment beside it in the section's shipped YAMLs (the first one found)."""
    out: dict[str, str] = {}
    for name in COMMENTED.get(section, []):
        for line in (ROOT / "tune_configs" / f"{name}.yaml").read_text().splitlines():
            if m := LINE.match(line):
                out.setdefault(m.group(1), m.group(2).strip())
    return out


SECTIONS = [  # (title, where the files are, the models to document)
    ("Experiments", "tune_configs/experiments/ (rllib-office train FILE)",
     "rllib_office.orchestration.config.experiment",
     ["Experiment", "SACParams", "OnlineSchedule", "PretrainSchedule", "PlanningSchedule", "EnsembleSchedule",
      "ModelPredictiveOptions", "ScreenedPolicyOptions", "CQLParams", "IQLParams", "TQCParams", "MARWILParams",
      "BCParams", "ScoreParams"]),
    ("Sweeps", "tune_configs/sweeps/ (rllib-office sweep NAME)", "rllib_office.orchestration.config.sweep",
     ["Sweep", "ExperimentRef", "Domain", "PretrainStage", "Resources"]),
    ("Datasets", "tune_configs/datasets/ (rllib-office dataset generate NAME)", "rllib_office.data.config",
     ["DatasetConfig", "Uniform", "BehaviourSpec"]),
    ("Scenarios", "tune_configs/scenarios/ (rllib-office baselines --scenario NAME)", "rllib_office.sim.scenario",
     ["Scenario", "Responses", "MultiplierParams", "CurtailShiftParams"]),
    ("Planning models", "tune_configs/planning/ (rllib-office planning train NAME)", "rllib_office.planning.config",
     ["PlanningModelConfig"]),
]  # fmt: skip

BOUNDS = ((at.Ge, ">= {}", "ge"), (at.Gt, "> {}", "gt"), (at.Le, "<= {}", "le"), (at.Lt, "< {}", "lt"))


def _bounds(metadata: list) -> list[str]:
    out = []
    for m in metadata:
        for kind, fmt, attr in BOUNDS:
            if isinstance(m, kind):
                out.append(fmt.format(getattr(m, attr)))
        if isinstance(m, at.MinLen):
            out.append(f"at least {m.min_length} item{'s' if m.min_length != 1 else ''}")
        if getattr(m, "pattern", None):
            out.append(f"matches `{m.pattern}`")
        if getattr(m, "allow_inf_nan", None) is False:
            out.append("finite")
    return out


def _type(tp: typing.Any) -> str:
    """A short readable type: `int`, `list[int >= 1]`, `one of a, b`, `Domain`."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is typing.Literal:
        return "one of " + ", ".join(f"`{a}`" for a in args)
    if origin is typing.Annotated:
        inner = _type(args[0])
        found = [b for m in args[1:] for b in _bounds(getattr(m, "metadata", [m]))]
        return f"{inner} ({', '.join(found)})" if found else inner
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        parts = [_type(a) for a in args if a is not type(None)]
        return " or ".join(parts) + (" (optional)" if type(None) in args else "")
    if origin in (list, tuple, dict):
        return f"{origin.__name__}[{', '.join(_type(a) for a in args if a is not Ellipsis)}]"
    if isinstance(tp, type):
        return tp.__name__
    return re.sub(r"typing\.", "", str(tp))


def model_table(model: type[BaseModel], comments: dict[str, str]) -> list[str]:
    doc = " ".join((model.__doc__ or "").split("\n\n")[0].split())
    lines = [
        f"### `{model.__name__}`",
        "",
        doc,
        "",
        "| field | type | allowed | default | meaning |",
        "|---|---|---|---|---|",
    ]
    for name, f in model.model_fields.items():
        allowed = ", ".join(_bounds(f.metadata)) or ""
        default = "required" if f.is_required() else f"`{f.get_default(call_default_factory=True)!r}`"
        meaning = (f.description or comments.get(name, "")).replace("|", "/")
        lines.append(f"| `{name}` | {_type(f.annotation).replace('|', '/')} | {allowed} | {default} | {meaning} |")
    return [*lines, ""]


def reference() -> str:
    import importlib

    out = [INTRO]
    for title, where, module, names in SECTIONS:
        mod = importlib.import_module(module)
        out += [f"## {title}", "", f"Files: `{where.split(' (')[0]}` ({where.split(' (')[1]}", ""]
        for name in names:
            out += model_table(getattr(mod, name), yaml_comments(title))
    return "\n".join(out).rstrip() + "\n"


def main() -> int:
    text = reference()
    if "--check" in sys.argv:
        if not OUT.exists() or OUT.read_text() != text:
            print(f"{OUT} is stale: run .venv/bin/python scripts/config_reference.py", file=sys.stderr)
            return 1
        return 0
    OUT.write_text(text)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
