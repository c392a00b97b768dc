"""Atomic writes of results: files and whole result directories.

A file is written to a temporary file beside it and renamed over it. A result directory is built in a
sibling temporary directory and exchanged with the old one in one atomic step only when complete, so a
crashed or interrupted run leaves the earlier results intact; see :func:`atomic_directory`.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import json
import math
import os
import re
import shutil
import signal
import stat
import sys
import tempfile
import unicodedata
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .errors import InputError

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no lock
    fcntl = None  # type: ignore[assignment]

__all__ = [
    "MANIFEST",
    "atomic_write_text",
    "atomic_directory",
    "check_output_dir",
    "check_output_file",
    "clean_stale_temporaries",
    "partial_path",
    "read_manifest",
    "dump_json",
    "dump_yaml",
    "to_jsonable",
    "write_layout",
]


def to_jsonable(obj: Any) -> Any:
    """Plain JSON types: numpy scalars and arrays to Python, non-finite floats to ``None``."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer, int)):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        x = float(obj)
        return x if math.isfinite(x) else None
    return obj


def dump_json(obj: Any, *, indent: int | None = 2) -> str:
    """JSON text with non-finite numbers as null (strict JSON)."""
    return json.dumps(to_jsonable(obj), indent=indent, allow_nan=False) + "\n"


def dump_yaml(obj: Any) -> str:
    """YAML text, block style, keys in insertion order; short numeric lists in flow style."""

    class _Dumper(yaml.SafeDumper):
        pass

    def _list(dumper: yaml.SafeDumper, data: list) -> yaml.Node:
        flow = all(isinstance(x, (int, float, str)) for x in data) and len(data) <= 12
        return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)

    def _dict(dumper: yaml.SafeDumper, data: dict) -> yaml.Node:
        flow = set(data) <= {"name", "position", "axis"} and len(data) == 3
        return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)

    _Dumper.add_representer(list, _list)
    _Dumper.add_representer(dict, _dict)
    return yaml.dump(to_jsonable(obj), Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=110)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory and ``os.replace``."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; results are ordinary files
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


# --------------------------------------------------------------------------------------------------------
# Result directories
# --------------------------------------------------------------------------------------------------------
#
# A command that writes a result directory OUT builds it in a sibling temporary directory
# ``.OUT.tmp-<pid>-<random>`` and, under a lock on OUT's parent, swaps it in with one atomic
# renameat2(RENAME_EXCHANGE) (Linux; else two renames under the same lock). Before the swap, the files of
# the old OUT that no layout-opt run wrote (a user's notes) are hard-linked (else copied) into the new
# one; the files the previous run listed in its manifest and this run does not write are dropped. The
# manifest ``OUT/.layout-opt.json`` names the command, the version and the files of the run; it marks OUT
# as a result directory. An existing, non-empty OUT without a manifest is someone else's directory and is
# refused (InputError, exit 2) unless the command was given --force.

MANIFEST = ".layout-opt.json"
_TMP_TAG = ".tmp-"
_RENAME_EXCHANGE = 2  # <linux/fs.h>
_AT_FDCWD = -100


def _show(p: str | Path) -> str:
    """The path as typed, quoted (repr) when it holds control characters, so an error stays one line."""
    s = str(p)
    return s if s.isprintable() else repr(s)


def _writable(d: Path) -> bool:
    """Writable by us and not marked read-only (no write bit: also refused for root, who may write anyway)."""
    try:
        mode = d.stat().st_mode
    except OSError:
        return False
    return os.access(d, os.W_OK | os.X_OK) and bool(mode & 0o222)


def read_manifest(path: str | Path) -> dict | None:
    """The manifest of a result directory, or None when ``path`` holds no (readable, well-formed) manifest."""
    try:
        data = json.loads((Path(path) / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    if not (isinstance(data, dict) and isinstance(data.get("files"), list)
            and all(isinstance(f, str) for f in data["files"])):
        return None
    return data


def partial_path(path: str | Path) -> Path:
    """Where an interrupted run puts its partial result: ``<path>.partial`` beside ``path``."""
    p = Path(path)
    return p.with_name(p.name + ".partial")


def check_output_dir(path: str | Path, *, force: bool = False, flag: str = "--out") -> Path:
    """Refuse an output directory that a command could not, or must not, replace; before any computation.

    Refused (:class:`InputError`, one line): a path with control characters (e.g. a name ending in a
    newline); a path that is a symbolic link, a file or anything else but a
    directory; the current directory or one containing it; a mount point; a read-only directory, or a
    path whose nearest existing parent is read-only or not a directory; an existing, non-empty directory
    that is not a layout-opt result directory (no manifest), unless ``force``.

    Returns
    -------
    Path
        ``path`` as a Path.
    """
    if str(path) == "" or "\0" in str(path):
        raise InputError(f"{flag} {_show(path)}: expected a directory path")
    if any(unicodedata.category(c) == "Cc" for c in str(path)):
        raise InputError(f"{flag} {_show(path)}: the path holds control characters (a newline, a tab, ...)")
    p = Path(path)
    parent = p.absolute().parent
    if parent.is_dir():
        with _locked(parent):  # no layout-opt writer swaps the directory while we look at it
            return _check(p, force=force, flag=flag)
    return _check(p, force=force, flag=flag)


def _check(p: Path, *, force: bool, flag: str) -> Path:
    shown = f"{flag} {_show(p)}"
    if p.is_symlink():
        raise InputError(f"{shown}: is a symbolic link; give the directory itself (it would replace the link)")
    if p.exists() and not p.is_dir():
        raise InputError(f"{shown}: exists and is not a directory (it would be replaced)")
    resolved = p.resolve()
    try:
        cwd = Path.cwd().resolve()
    except OSError:  # the working directory was removed
        cwd = None
    if cwd is not None and (resolved == cwd or resolved in cwd.parents):
        raise InputError(f"{shown}: is the current directory or contains it; give a subdirectory for the results")
    if p.is_dir():
        if os.path.ismount(p):
            raise InputError(f"{shown}: is a mount point; give a subdirectory for the results")
        if not _writable(p):
            raise InputError(f"{shown}: the directory is read-only")
        if not force and read_manifest(p) is None and _nonempty(p):
            raise InputError(f"{shown}: exists and is not a layout-opt result directory (no {MANIFEST}); give a "
                             "new or empty directory, or pass --force to write into it (other files are kept)")
    parent = resolved.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{shown}: {_show(parent)} is not a directory")
    if not _writable(parent):
        raise InputError(f"{shown}: cannot write beside it, {_show(parent)} is read-only")
    return p


def check_output_file(path: str | Path, *, flag: str = "--out") -> Path:
    """Refuse an output file path before any computation (:class:`InputError`, one line).

    Refused: control characters in the path; a symbolic link (writing would replace the link, not its
    target); an existing directory or anything else but a regular file; a path whose nearest existing
    parent is not a directory or is read-only; an existing read-only file. An existing regular file is
    replaced (atomically).
    """
    if str(path) == "" or "\0" in str(path):
        raise InputError(f"{flag} {_show(path)}: expected a file path")
    if any(unicodedata.category(c) == "Cc" for c in str(path)):
        raise InputError(f"{flag} {_show(path)}: the path holds control characters (a newline, a tab, ...)")
    p = Path(path)
    shown = f"{flag} {_show(p)}"
    if p.is_symlink():
        raise InputError(f"{shown}: is a symbolic link; give the file itself (writing would replace the link)")
    if p.is_dir():
        raise InputError(f"{shown}: is a directory; give a file name")
    if p.exists() and not p.is_file():
        raise InputError(f"{shown}: exists and is not a regular file")
    if p.exists() and not (p.stat().st_mode & 0o222):
        raise InputError(f"{shown}: the file is read-only")
    parent = p.absolute().parent
    while not parent.exists() and not parent.is_symlink():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{shown}: {_show(parent)} is not a directory")
    if not _writable(parent):
        raise InputError(f"{shown}: cannot write there, {_show(parent)} is read-only")
    return p


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # e.g. PermissionError: the process exists
        return True
    return True


def clean_stale_temporaries(path: str | Path) -> list[Path]:
    """Remove the temporary directories of ``path`` left by dead processes (kill -9, power loss).

    Temporaries are named ``.<name>.tmp-<pid>-<random>`` (also the pre-manifest ``.<name>.old-<pid>``);
    those whose process is not alive are removed. Returns the removed paths.
    """
    target = Path(path)
    removed = []
    pattern = re.compile(re.escape(f".{target.name}") + r"\.(?:tmp-|old-)(\d+)(?:-[A-Za-z0-9_]+)?")
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return removed
    for entry in entries:
        m = pattern.fullmatch(entry.name)
        if m and entry.is_dir(follow_symlinks=False) and not _pid_alive(int(m.group(1))):
            shutil.rmtree(entry.path, ignore_errors=True)
            removed.append(Path(entry.path))
    return removed


def _libc_renameat2():
    if not sys.platform.startswith("linux"):
        return None
    try:
        fn = ctypes.CDLL(None, use_errno=True).renameat2  # glibc >= 2.28
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    fn.restype = ctypes.c_int
    return fn


_renameat2 = _libc_renameat2()


def _exchange(a: Path, b: Path) -> bool:
    """Swap two existing paths atomically; False when the system or file system cannot (nothing done)."""
    if _renameat2 is None:
        return False
    if _renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(a), None, str(b))


@contextlib.contextmanager
def _locked(directory: Path) -> Iterator[None]:
    """An exclusive flock on ``directory`` itself (no lock file left behind); SIGINT/SIGTERM held off inside."""
    fd = -1
    for how in ("directory", "lock file") if fcntl is not None else ():
        try:
            if how == "directory":
                fd = os.open(directory, os.O_RDONLY)
            else:  # a file system without flock on directories
                fd = os.open(directory / ".layout-opt.lock", os.O_RDWR | os.O_CREAT, 0o666 & ~_umask())
            fcntl.flock(fd, fcntl.LOCK_EX)
            break
        except OSError:  # neither: unlocked (a read-only parent, where nothing can be written anyway)
            if fd >= 0:
                os.close(fd)
            fd = -1
        except BaseException:
            if fd >= 0:
                os.close(fd)
            raise
    masked = hasattr(signal, "pthread_sigmask")
    old_mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM}) if masked else None
    try:
        yield
    finally:
        if masked:
            signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)  # a signal that came meanwhile arrives now
        if fd >= 0:
            os.close(fd)  # releases the lock


def _nonempty(d: Path) -> bool:
    with os.scandir(d) as it:
        return any(True for _ in it)


def _files(root: Path) -> list[str]:
    """Relative POSIX paths of the files (and symlinks) under ``root``, sorted; the manifest excluded."""
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel = Path(dirpath).relative_to(root)
        for name in filenames + [d for d in dirnames if (Path(dirpath) / d).is_symlink()]:
            out.append((rel / name).as_posix())
    return sorted(f for f in out if f != MANIFEST)


def _keep_foreign(old: Path, new: Path, drop: set[str]) -> None:
    """Hard-link (else copy) every file and empty directory of ``old`` not in ``drop`` into ``new``."""
    for dirpath, dirnames, filenames in os.walk(old):
        here = Path(dirpath)
        rel = here.relative_to(old)
        links = [d for d in dirnames if (here / d).is_symlink()]
        for name in filenames + links:
            r = (rel / name).as_posix()
            if r == MANIFEST or r in drop:
                continue
            dst = new / r
            src = here / name
            try:
                if dst.exists() or dst.is_symlink():
                    raise FileExistsError(r)
                dst.parent.mkdir(parents=True, exist_ok=True)
            except (FileExistsError, NotADirectoryError):
                raise InputError(f"{_show(old)}: cannot keep {r!r}, this run writes a file or directory of "
                                 "that name; the old directory is left as it was") from None
            try:
                os.link(src, dst, follow_symlinks=False)
            except OSError:
                shutil.copy2(src, dst, follow_symlinks=False)
        if not dirnames and not filenames and rel != Path("."):
            d = new / rel
            if not d.is_dir():
                d.mkdir(parents=True)
                shutil.copystat(here, d)


@contextlib.contextmanager
def atomic_directory(path: str | Path, *, command: str = "layout-opt", force: bool = False) -> Iterator[Path]:
    """Yield a fresh temporary directory; on success it replaces ``path`` in one atomic step.

    On any exception (including KeyboardInterrupt) the temporary directory is removed and ``path`` is
    left as it was. On success ``path`` holds the run's files, its manifest (:data:`MANIFEST`: command,
    version, files) and every file of the old ``path`` that no earlier run listed in its manifest (a
    user's files survive); the files of the earlier run that this run does not write are gone.

    Parameters
    ----------
    path : str or Path
        The result directory; refused (:class:`InputError`) as :func:`check_output_dir` says.
    command : str
        The command recorded in the manifest.
    force : bool
        Also write into an existing directory that is not a result directory (its files are kept).
    """
    from . import __version__

    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    clean_stale_temporaries(target)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}{_TMP_TAG}{os.getpid()}-", dir=target.parent))
    try:
        os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp creates 0700
        yield tmp
        files = _files(tmp)
        manifest = {"layout-opt": "result directory", "command": command, "version": __version__, "files": files}
        atomic_write_text(tmp / MANIFEST, dump_json(manifest))
        with _locked(target.parent):
            _check(target, force=force, flag="output directory")  # what a command checked may have changed
            if target.is_dir():
                previous = read_manifest(target)
                _keep_foreign(target, tmp, set(files) | set(previous["files"] if previous else ()))
                os.chmod(tmp, stat.S_IMODE(target.stat().st_mode))
                if not _exchange(tmp, target):
                    aside = Path(tempfile.mkdtemp(prefix=f".{target.name}{_TMP_TAG}{os.getpid()}-",
                                                  dir=target.parent))
                    os.replace(target, aside)  # onto the empty directory
                    try:
                        os.replace(tmp, target)
                    except BaseException:
                        os.replace(aside, target)
                        raise
                    tmp = aside
            else:
                os.replace(tmp, target)  # nothing there yet
                tmp = None
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)  # the unfinished run, or the previous result after the swap


def write_layout(path: str | Path, layout: Any) -> None:
    """Write a :class:`~layout_opt.model.Layout` as a layout file, atomically.

    Parameters
    ----------
    path : str or Path
        The YAML file to write (its directory is created); written to a temporary file beside it and
        renamed over it, so a reader never sees half a file.
    layout : Layout
        N accelerometers: positions (N, 3) [m] and unit axes (N, 3) in the body frame, size a [m], names,
        units and meta; written as :meth:`Layout.to_mapping` gives them.

    Returns
    -------
    None

    See Also
    --------
    layout_opt.export.write_exports : the CSV, ``.mat``, JSON, placement and HTML files written beside it.
    """
    atomic_write_text(path, dump_yaml(layout.to_mapping()))
