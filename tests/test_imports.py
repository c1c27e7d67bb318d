"""The package's import graph: no side effects that load Ray below rl/, no cycles between parts
nor between modules, RLlib under rl/ alone, and orchestration's layers importing only downward.

The parts are the subpackages (sim, planning, data, rl, orchestration) and the top-level
modules (cli, errors, paths, ...), the package root among them. Every import counts, the ones
inside functions too: a lazy import still ties the two parts together.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import rllib_office

PACKAGE = Path(rllib_office.__file__).parent


def _part(module: str) -> str | None:
    """`rllib_office.sim.env` -> `rllib_office.sim`; None outside the package."""
    parts = module.split(".")
    if parts[0] != "rllib_office":
        return None
    return ".".join(parts[:2])


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(rel[:-1] if rel[-1] == "__init__" else rel)


def _imported(path: Path, parents: bool = True) -> set[str]:
    """Every module `path` imports (`from rllib_office import x` names x when x is a module);
    `parents=False`: `from a import b` names `a` only when some name is not a module of it."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join([*base, *([node.module] if node.module else [])])
            else:
                module = node.module or ""
            subs = set()
            for alias in node.names:
                sub = PACKAGE.parent / Path(*f"{module}.{alias.name}".split("."))
                if sub.with_suffix(".py").exists() or (sub / "__init__.py").exists():
                    subs.add(f"{module}.{alias.name}")
            found.update(subs)
            if parents or len(subs) < len(node.names):  # a name from the module itself
                found.add(module)
    return found


def import_graph() -> dict[str, set[str]]:
    """part -> the other parts it imports."""
    graph: dict[str, set[str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        src = _part(_module_name(path))
        deps = {_part(m) for m in _imported(path)} - {None, src}
        graph.setdefault(src, set()).update(deps)
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of `graph` as a path [a, b, ..., a], or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for dep in sorted(graph.get(node, ())):
            if state.get(dep) == 1:
                return path[path.index(dep) :] + [dep]
            if dep not in state and (cycle := visit(dep)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_no_import_cycle_between_parts():
    graph = import_graph()
    assert {"rllib_office.sim", "rllib_office.rl", "rllib_office.orchestration"} <= set(graph)
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_cycle_finder_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set(), "c": {"a", "b"}}) is None


def test_sim_planning_control_and_blackbox_never_load_ray():
    """The simulator, the planning model, the controllers' shared tables and the black-box
    controllers are numpy (and Optuna): none of them needs Ray to import or run."""
    code = (
        "import importlib, pkgutil, sys\n"
        "import rllib_office.sim, rllib_office.planning, rllib_office.control, rllib_office.blackbox\n"
        "for pkg in (rllib_office.sim, rllib_office.planning, rllib_office.control, rllib_office.blackbox):\n"
        "    for m in pkgutil.iter_modules(pkg.__path__, pkg.__name__ + '.'):\n"
        "        importlib.import_module(m.name)\n"
        "import gymnasium as gym\n"
        "gym.spec('rllib_office/OfficeLearn-v0'); gym.spec('rllib_office/OfficePlanning-v0')\n"
        "loaded = sorted(m for m in sys.modules if m == 'ray' or m.startswith('ray.'))\n"
        "assert not loaded, loaded[:5]\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]


def test_sac_behaviour_is_found_without_importing_it_first():
    code = (
        "import sys\n"
        "from rllib_office.data.behaviour import get_behaviour\n"
        "assert 'rllib_office.orchestration.training.sac_behaviour' not in sys.modules\n"
        "fn = get_behaviour('sac')\n"
        "assert fn.__module__ == 'rllib_office.orchestration.training.sac_behaviour', fn.__module__\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]


def _resolves(dotted: str) -> bool:
    """`rllib_office.a.b.name`: the longest importable module prefix has the rest as attributes."""
    import importlib

    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ModuleNotFoundError:
            continue
        for attr in parts[i:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


def test_every_dotted_name_the_code_and_docs_cite_exists():
    """A docstring or page that names `rllib_office.x.y` names something real (a move left one
    naming a module that did not exist)."""
    import re

    root = PACKAGE.parent
    texts = [*PACKAGE.rglob("*.py"), root / "README.md", *(root / "docs").glob("*.md"), root / "pyproject.toml"]
    cited = {m for p in texts for m in re.findall(r"rllib_office(?:\.[A-Za-z_][A-Za-z_0-9]*)+", p.read_text())}
    cited.discard("rllib_office.behaviours")  # the entry-point group of dataset behaviours, not a module
    cited.discard("rllib_office.algorithms")  # the entry-point group of registered algorithms, likewise
    assert cited, "the scan found no names"
    missing = sorted(m for m in cited if not _resolves(m))
    assert not missing, f"named but not found: {missing}"


def module_graph() -> dict[str, set[str]]:
    """module -> the package's modules it names in an import, at module level or in a function.
    `from a import b` names `a.b` when that is a module, else `a` (its `__init__`); the parent
    packages Python runs first are left out: every module would otherwise reach the root, whose
    `__init__` registers the envs."""
    modules = {_module_name(p) for p in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        name = _module_name(path)
        graph[name] = (_imported(path, parents=False) & modules) - {name}
    return graph


def test_no_import_cycle_between_modules():
    """Within a part too: config/experiment.py had imported training/train.py, which imports it
    (a circle of 6 orchestration modules)."""
    graph = module_graph()
    assert "rllib_office.orchestration.config.experiment" in graph and "rllib_office.sim.baselines" in graph
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def _rllib_imports(path: Path) -> list[str]:
    """The `ray.rllib` modules `path` imports (statements, and import_module/__import__ of a literal)."""
    named: list[str] = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            named += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            named += [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant):
            func = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
            if func in ("import_module", "__import__") and isinstance(node.args[0].value, str):
                named.append(node.args[0].value)
    return sorted({n for n in named if n == "ray.rllib" or n.startswith("ray.rllib.")})


def test_rllib_is_imported_under_rl_only():
    """RLlib's API is the glue's (rl/): orchestration hands rl/ values, never RLlib objects."""
    outside = {
        str(p.relative_to(PACKAGE)): found
        for p in sorted(PACKAGE.rglob("*.py"))
        if p.relative_to(PACKAGE).parts[0] != "rl" and (found := _rllib_imports(p))
    }
    assert not outside, f"ray.rllib imported outside rllib_office/rl/: {outside}"
    assert _rllib_imports(PACKAGE / "rl" / "sac.py"), "the scan found no ray.rllib import where there are some"


# orchestration's rooms, lowest first: each imports only rooms before it (data flows config ->
# training -> results -> figures; the quickstart drives a sweep and its report; the advisor
# drives the registry's controllers on a building's log, and its bench times it).
ORCHESTRATION_LAYERS = ("cluster", "config", "scoring", "training", "advisor", "bench", "report", "quickstart")


def _layer(module: str) -> int | None:
    parts = module.split(".")
    if parts[:2] != ["rllib_office", "orchestration"] or len(parts) < 3:
        return None
    return ORCHESTRATION_LAYERS.index(parts[2])


def test_orchestration_imports_only_downward():
    """The experiment schema (config/) reads no run folder through training/; training/ never
    imports report/ (the quickstart, above both, runs a sweep and then its report)."""
    rooms = {p.name.removesuffix(".py") for p in (PACKAGE / "orchestration").iterdir()} - {"__init__", "__pycache__"}
    assert rooms <= set(ORCHESTRATION_LAYERS), f"a room without a layer: {sorted(rooms - set(ORCHESTRATION_LAYERS))}"
    upward = sorted(
        f"{a} -> {b}"
        for a, deps in module_graph().items()
        for b in deps
        if _layer(a) is not None and _layer(b) is not None and _layer(b) > _layer(a)
    )
    assert not upward, f"imports up orchestration's layers: {upward}"
