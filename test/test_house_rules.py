"""The structure the suite keeps (../shared/STYLE.md), checked on the sources so that it stays so.

- the import graph of the packages has no cycle, counting imports inside functions;
- no module imports another module's ``_private`` names;
- the chain that runs on a real machine (CAN bridge, estimator, controller) imports no simulator;
- cores import no rclpy: only nodes, the ROS runtime, the lean executor and the live tuner do;
- the loopback default is set where nodes start, not as an import side effect (no ``noqa: E402``);
- every ``pytest.raises`` checks the message;
- no module spells a topic name of the suite: the nodes take them from ``hydrodamp_common.topics``.
"""
from __future__ import annotations

import ast
import re
from pathlib import Path

from conftest import REPO

SRC = REPO / "src"


def modules() -> dict[str, Path]:
    """Every module of the packages by its dotted name."""
    out = {}
    for p in sorted(SRC.glob("hydrodamp_*/hydrodamp_*/**/*.py")):
        rel = p.relative_to(p.parents[len(p.relative_to(SRC).parts) - 2])
        name = ".".join(rel.with_suffix("").parts)
        out[name.removesuffix(".__init__")] = p
    return out


def imports_of(name: str, path: Path, known: set[str]) -> list[tuple[str, list[str], int]]:
    """(imported module, names taken from it, line) for every import statement anywhere in the file."""
    pkg = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [(a.name, [], node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = pkg.split(".")
                parts = parts[:len(parts) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            names = [a.name for a in node.names]
            subs = [f"{base}.{n}" for n in names if f"{base}.{n}" in known]
            out += [(s, [], node.lineno) for s in subs]
            rest = [n for n in names if f"{base}.{n}" not in known]
            if rest or not subs:
                out.append((base, rest, node.lineno))
    return out


def graph() -> dict[str, set[str]]:
    mods = modules()
    known = set(mods)
    g = {}
    for name, path in mods.items():
        g[name] = {m for m, _, _ in imports_of(name, path, known) if m in known and m != name}
    return g


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in g[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))
    for v in g:
        if v not in index:
            visit(v)
    return out


def test_cycle_finder_finds_a_cycle():
    # the checker itself: a three-module loop and a self-contained tree
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_import_graph_has_no_cycle():
    assert cycles(graph()) == []


def test_no_module_imports_another_modules_private_names():
    mods = modules()
    bad = []
    for name, path in mods.items():
        for mod, names, line in imports_of(name, path, set(mods)):
            if mod.startswith("hydrodamp_"):
                bad += [f"{path.relative_to(REPO)}:{line} imports {mod}.{n}" for n in names
                        if n.startswith("_") and not n.startswith("__")]
    assert bad == []


def test_the_machine_chain_imports_no_simulator():
    g = graph()
    reach = {}

    def closure(m):
        if m not in reach:
            reach[m] = set()
            for d in g[m]:
                reach[m] |= {d} | closure(d)
        return reach[m]
    for top in ("hydrodamp_can_bridge.can_bridge_node", "hydrodamp_estimator.estimator_node",
                "hydrodamp_controller.controller_node"):
        plant = sorted(m for m in closure(top) if m.startswith("hydrodamp_plant"))
        assert plant == [], f"{top} pulls in {plant}"


ROS_ALLOWED = re.compile(r"(_node|ros_runtime|lean_executor|live|lever_source|inspect_view|live_session)$")


def test_cores_import_no_rclpy():
    mods = modules()
    bad = []
    for name, path in mods.items():
        leaf = name.rsplit(".", 1)[-1]
        for mod, _, line in imports_of(name, path, set(mods)):
            if mod.split(".")[0] in ("rclpy", "rcl_interfaces", "sensor_msgs", "std_msgs") and not ROS_ALLOWED.search(leaf):
                tree = ast.parse(path.read_text())
                # a function-level import to defer rclpy for one sub-command is allowed
                top = any(isinstance(n, (ast.Import, ast.ImportFrom)) and n.lineno == line for n in tree.body)
                if top:
                    bad.append(f"{path.relative_to(REPO)}:{line} imports {mod}")
    assert bad == []


def test_no_noqa_e402_left():
    hits = [f"{p.relative_to(REPO)}:{i + 1}" for p in SRC.rglob("*.py")
            for i, line in enumerate(p.read_text().splitlines()) if "noqa: E402" in line]
    assert hits == []


def test_every_pytest_raises_checks_the_message():
    bad = []
    for p in list(SRC.glob("*/test/*.py")) + list((REPO / "test").glob("*.py")):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.With):
                for item in node.items:
                    call = item.context_expr
                    if (isinstance(call, ast.Call) and getattr(call.func, "attr", "") == "raises"
                            and not any(k.arg == "match" for k in call.keywords) and item.optional_vars is None):
                        bad.append(f"{p.relative_to(REPO)}:{node.lineno}")
    assert bad == [], "pytest.raises without match= (or `as e` to check str(e.value)): " + ", ".join(bad)


# what a package's import needs from rosdep (ROS packages by their own name; Python libraries by
# their rosdistro key); dask/distributed are optional (a fleet on a cluster) and installed by pip
ROSDEP = {"numpy": "python3-numpy", "scipy": "python3-scipy", "yaml": "python3-yaml", "numba": "python3-numba",
          "matplotlib": "python3-matplotlib", "can": "python3-can", "cantools": "python3-cantools-pip",
          "rosbags": "python3-rosbags-pip", "mcap": "mcap-ros2-support", "mcap_ros2": "mcap-ros2-support"}
ROS_PACKAGES = {"rclpy", "rcl_interfaces", "builtin_interfaces", "std_msgs", "sensor_msgs", "diagnostic_msgs",
                "std_srvs", "rosgraph_msgs", "ament_index_python", "geometry_msgs"}
OPTIONAL = {"dask", "distributed"}


def needed_dependencies(pkg: str) -> set[str]:
    mods = modules()
    need = set()
    for name, path in mods.items():
        if not name.startswith(pkg + ".") and name != pkg:
            continue
        for mod, _, _ in imports_of(name, path, set(mods)):
            top = mod.split(".")[0]
            if top.startswith("hydrodamp_") and top != pkg:
                need.add(top)
            elif top in ROS_PACKAGES:
                need.add(top)
            elif top in ROSDEP:
                need.add(ROSDEP[top])
    return need


def test_every_package_xml_lists_what_the_package_imports():
    import xml.etree.ElementTree as ET
    missing = {}
    for xml in sorted(SRC.glob("hydrodamp_*/package.xml")):
        pkg = xml.parent.name
        listed = {e.text for e in ET.parse(xml).getroot() if e.tag in ("exec_depend", "depend")}
        gap = needed_dependencies(pkg) - listed
        if gap:
            missing[pkg] = sorted(gap)
    assert missing == {}


TOPIC_LITERAL = re.compile(r"""["']/hydrodamp/""")


def test_no_module_spells_a_topic_name():
    """A rename of a topic is one edit of hydrodamp_common.topics (which docs/topics.md is generated
    from), not a search across packages. Help texts and docstrings may name topics; code may not."""
    found = []
    for name, path in modules().items():
        if name == "hydrodamp_common.topics":
            continue
        tree = ast.parse(path.read_text())
        docs = {id(n.body[0].value) for n in ast.walk(tree)
                if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef))
                and n.body and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
        for n in ast.walk(tree):
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs \
                    and n.value.startswith("/hydrodamp/"):
                found.append(f"{path.relative_to(REPO)}:{n.lineno}: {n.value}")
            elif isinstance(n, ast.JoinedStr) and n.values and isinstance(n.values[0], ast.Constant) \
                    and str(n.values[0].value).startswith("/hydrodamp/"):
                found.append(f"{path.relative_to(REPO)}:{n.lineno}: f-string {n.values[0].value}...")
    assert not found, "\n".join(found)
