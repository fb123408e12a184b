"""Mend the ROS 2 Jazzy PyPI wheels' exported CMake targets for this interpreter.

The wheels' ``share/*/cmake/*rosidl_generator_py*Export.cmake`` files name the wheel build
machine's include directories (``/opt/python/cp3XX-cp3XX/...``), so building a custom interface
package fails in CMake's generate step ("includes non-existent path"). This rewrites those two
paths to this interpreter's Python include directory and numpy's include directory. Idempotent.
"""

import pathlib
import re
import sys
import sysconfig

import numpy

_PY_INCLUDE = re.compile(r"/opt/python/cp3\d+-cp3\d+/include/python3\.\d+")
_NUMPY_INCLUDE = re.compile(
    r"/opt/python/cp3\d+-cp3\d+/lib/python3\.\d+/site-packages/numpy/(?:_core|core)/include")


def mend(prefix: pathlib.Path) -> int:
    """Rewrite the foreign include paths under ``prefix/share``; return how many files changed."""
    py_include = sysconfig.get_paths()["include"]
    np_include = numpy.get_include()
    changed = 0
    for path in sorted(prefix.glob("share/*/cmake/*rosidl_generator_py*Export.cmake")):
        text = path.read_text()
        mended = _NUMPY_INCLUDE.sub(np_include, text)
        mended = _PY_INCLUDE.sub(py_include, mended)
        if mended != text:
            path.write_text(mended)
            changed += 1
    leftover = [p for p in prefix.glob("share/*/cmake/*.cmake") if "/opt/python/" in p.read_text()]
    if leftover:
        print(f"mend_ros_wheels: foreign paths remain in {leftover[0]}", file=sys.stderr)
        return -1
    return changed


if __name__ == "__main__":
    count = mend(pathlib.Path(sys.prefix))
    if count < 0:
        sys.exit(1)
    print(f"mend_ros_wheels: {count} CMake export file(s) rewritten under {sys.prefix}/share")
