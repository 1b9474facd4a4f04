from pathlib import Path

from setuptools import Extension, find_packages, setup

# the one place of the version: the repository's VERSION file
VERSION = (Path(__file__).resolve().parents[2] / "VERSION").read_text().strip()

# The compiled ETDRK4 step of the flexible vehicle (marsis_sim/physics/vehicle/kernel.py).
# optional: without a C compiler the build goes on and the plant uses the Python step.
ETDRK4 = Extension("marsis_sim.physics.vehicle._etdrk4", ["marsis_sim/physics/vehicle/_etdrk4.c"],
                   depends=["marsis_sim/physics/vehicle/plant_step.h"], extra_compile_args=["-O3", "-ffp-contract=off"], optional=True)

package_name = "marsis_sim"
setup(
    name=package_name,
    version=VERSION,
    packages=find_packages(exclude=["test"]),
    py_modules=["marsis_sil_pytest"],
    ext_modules=[ETDRK4],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    entry_points={
        "console_scripts": [
            "plant = marsis_sim.nodes.plant_node:main",
            "disturbance = marsis_sim.nodes.disturbance_node:main",
            "recorder = marsis_sim.nodes.recorder_node:main",
            "faults = marsis_sim.nodes.fault_node:main",
            "scene = marsis_sim.nodes.scene_node:main",
            "marsis = marsis_sim.cli:main",
        ],
        # the SIL harness as a pytest plugin: the `marsis_sil` fixture (issue #9)
        "pytest11": ["marsis_sil = marsis_sil_pytest"],
    },
)
