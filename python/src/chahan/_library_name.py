"""The model library's file name on this platform: shared by setup.py (which builds and
copies it) and the loader (which opens it), so the two cannot disagree."""

import sys


def library_file_name() -> str:
    if sys.platform == "darwin":
        return "libchahan.dylib"
    if sys.platform == "win32":
        return "chahan.dll"
    return "libchahan.so"
