# The extension's private entry points; the public API is in __init__.pyi.
from typing import Any

from . import MarkerFit as MarkerFit, Motion as Motion, Take as Take

def __getattr__(name: str) -> Any: ...
