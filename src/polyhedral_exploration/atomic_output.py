"""Output files written all or nothing: into a temporary file beside the target, renamed over it
when the writing succeeded; on an error the temporary file is removed and the target stays as it
was (absent, or the old file)."""
import contextlib
import os
import tempfile


@contextlib.contextmanager
def atomic_path(path):
    """Yields a temporary path beside `path` to write to; renamed to `path` on success."""
    folder = os.path.dirname(os.path.abspath(path))
    handle, temporary = tempfile.mkstemp(prefix=os.path.basename(path) + ".", suffix=".tmp",
                                         dir=folder)
    os.close(handle)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temporary, 0o666 & ~umask)  # as open() would create it, not mkstemp's 0600
    try:
        yield temporary
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(temporary)
        raise


@contextlib.contextmanager
def atomic_open(path, mode="w"):
    """open() of a temporary file beside `path`, renamed to `path` when the block succeeds."""
    with atomic_path(path) as temporary:
        with open(temporary, mode) as stream:
            yield stream
