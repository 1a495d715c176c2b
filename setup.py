"""ament_python package rail_adhesion: core library, ROS 2 nodes and the rail-adhesion CLI."""

from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "rail_adhesion"
HERE = Path(__file__).parent


def tree(directory: str) -> list[tuple[str, list[str]]]:
    """data_files entries installing every file below `directory` under share/<package>/."""
    entries = []
    folders = sorted(p for p in (HERE / directory).rglob("*") if p.is_dir())
    for folder in [HERE / directory, *folders]:
        files = sorted(
            str(f.relative_to(HERE)) for f in folder.iterdir() if f.is_file() and f.suffix != ".pyc"
        )
        if files:
            entries.append((f"share/{PACKAGE}/{folder.relative_to(HERE)}", files))
    return entries


setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        *tree("config"),
        *tree("bags"),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="rail_adhesion maintainers",
    maintainer_email="maintainers@rail-adhesion.org",
    description="On-board low wheel-rail adhesion detection: simulator, estimator, detector.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "rail-adhesion = rail_adhesion.cli.main:console_main",
            "simulator = rail_adhesion.ros.nodes.simulator:main",
            "estimator = rail_adhesion.ros.nodes.estimator:main",
            "detector = rail_adhesion.ros.nodes.detector:main",
            "recorder = rail_adhesion.ros.nodes.recorder:main",
            "replay = rail_adhesion.ros.nodes.replay:main",
            "container = rail_adhesion.ros.nodes.container:main",
        ],
    },
)
