"""docs/architecture.md's dependency diagram is the CMake targets': for every library module
(rlnav_add_module in <module>/CMakeLists.txt, and the header-only rlnav::agent_configs), the rlnav
targets it links, public and private, are the ones its diagram line lists."""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cmake_links() -> dict[str, set[str]]:
    links: dict[str, set[str]] = {}
    for cmake in ROOT.glob("*/CMakeLists.txt"):
        text = re.sub(r"#.*", "", cmake.read_text())
        for name, body in re.findall(r"rlnav_add_module\(\s*(\w+)([^)]*)\)", text):
            links[name] = set(re.findall(r"rlnav::(\w+)", body)) - {"bullet"}
        for name, body in re.findall(r"target_link_libraries\(rlnav_(\w+)\s+INTERFACE([^)]*)\)",
                                     text):
            links[name] = set(re.findall(r"rlnav::(\w+)", body))
    return links


def diagram_links() -> dict[str, set[str]]:
    doc = (ROOT / "docs/architecture.md").read_text()
    block = doc.split("## Direction of dependencies", 1)[1].split("```", 2)[1]
    links = {}
    for line in block.strip().splitlines():
        name, _, rest = line.partition("→")
        rest = re.sub(r"\(.*\)", "", rest)
        links[name.strip()] = {t.strip() for t in rest.split(",") if t.strip()}
    return links


def test_the_dependency_diagram_is_the_cmake_targets():
    cmake, diagram = cmake_links(), diagram_links()
    assert {"io", "env", "agents", "agent_configs", "scenario_files", "scenarios", "run"} <= set(cmake)
    for name, targets in cmake.items():
        assert diagram.get(name) == targets, (name, targets, diagram.get(name))
