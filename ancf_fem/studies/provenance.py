"""What a result row records about its run: the installed version and the BLAS threads."""

import importlib.metadata
import os

__all__ = ["blas_threads", "package_version"]


def package_version():
    """The installed version of ``ancf_fem``, None in a source tree without install."""
    try:
        return importlib.metadata.version("ancf_fem")
    except importlib.metadata.PackageNotFoundError:
        return None


def blas_threads() -> str:
    """``OPENBLAS_NUM_THREADS`` as the caller set it, ``"default"`` if unset."""
    return os.environ.get("OPENBLAS_NUM_THREADS", "default")
