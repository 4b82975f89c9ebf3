"""Packaging for LabelImg-Rel.

The default class and predicate lists live in the top-level ``data/`` folder (so users find and
edit them in a checkout) and are installed as the ``labelimg_rel.data`` package, so the running
tool finds them next to its own code, never relative to the working directory.
"""

from setuptools import setup

setup(
    name="labelimg-rel",
    version="0.1.0",
    description="Scene-graph annotation (boxes + relations) for robot scenes, with VG export",
    long_description=open("README.md", encoding="utf-8").read(),
    long_description_content_type="text/markdown",
    python_requires=">=3.11",
    packages=[
        "labelimg_rel",
        "labelimg_rel.formats",
        "labelimg_rel.cli",
        "labelimg_rel.gui",
        "labelimg_rel.gui.canvas",
        "labelimg_rel.gui.panels",
        "labelimg_rel.data",
        "labelimg_rel.resources",
    ],
    package_dir={
        "labelimg_rel.data": "data",
        "labelimg_rel.resources": "resources",
    },
    package_data={
        "labelimg_rel.data": ["*.txt"],
        "labelimg_rel.resources": ["*.png", "*.svg", "*.txt"],
    },
    # ruamel.yaml reads ROS and OpenCV camera YAML: pure Python with no dependencies (its C
    # speedup is optional) and already pulled in by rosbags, so a camera_info file opens
    # without an extra.
    install_requires=["PyQt5>=5.15", "lxml>=4.9", "numpy>=1.24", "Pillow>=9.0",
                      "ruamel.yaml>=0.17"],
    extras_require={
        "test": ["pytest>=7", "pytest-qt>=4.2", "pytest-timeout>=2.1", "pytest-xdist>=3.0",
                 "ruff>=0.4", "mypy>=1.8"],
        "sgg": ["h5py>=3.0"],
        "ros": ["rosbags>=0.11,<0.12"],
        # Speed only: without them the same results come from Qt, the json module and the
        # streaming pose reader (pose tables: pyarrow's CSV reader first, pandas' next).
        "fast": ["simplejpeg>=1.7", "orjson>=3.8", "pandas>=2.0", "pyarrow>=14"],
        # Real third-party tools the interop tests read and write with (LabelImg's VOC
        # reader/writer, evo's TUM trajectories, the Visual Genome driver); tests skip
        # without them.
        "interop": ["labelImg==1.8.6", "evo>=1.28,<2", "visual_genome==1.1.1",
                    "pycocotools>=2.0,<3"],
    },
    entry_points={"console_scripts": ["labelimg-rel=labelimg_rel.cli:main"]},
)
