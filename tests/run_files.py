"""What the run tests compare two runs by: every file a run wrote, byte for byte."""

from pathlib import Path


def run_files(directory: Path) -> dict[str, bytes]:
    """Every file under ``directory``, by relative path, as bytes."""
    return {p.relative_to(directory).as_posix(): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}
