"""Where the project's files are.

The MJCF scenes live in the repository's top-level ``scenes/`` folder; the package
reaches them as its data folder ``optobal/_scenes`` (a link to ``../scenes`` in the
source tree, a real folder in a wheel: setuptools copies the files it points to), so an
editable install and a wheel find them the same way, through `importlib.resources`.
"""

from importlib.resources import files
from pathlib import Path

#: The package's scene folder: scenes/<robot>/robot.xml and scene_*.xml.
SCENES_DIR = Path(str(files("optobal") / "_scenes"))
