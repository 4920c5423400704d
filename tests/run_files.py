"""What the run tests compare two runs by (every file a run wrote, byte for byte), and a kill
in the middle of a run."""

from pathlib import Path


def run_files(directory: Path) -> dict[str, bytes]:
    """Every file under ``directory``, by relative path, as bytes."""
    return {p.relative_to(directory).as_posix(): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}


class Killed(BaseException):
    """Stands for a kill."""


def kill_before_row(monkeypatch, attempt: int):
    """Make the run die (:class:`Killed`) as it appends attempt ``attempt``'s row to
    ``attempts.csv``: the earlier attempts' rows written, that one's not, nor any checkpoint
    after it. Returns what lifts the kill."""
    from evofql.training.run_dir import RunDir

    append_rows = RunDir.append_rows

    def killed(self, name, rows):
        if name == RunDir.ATTEMPTS and rows and rows[0]["attempt"] == attempt:
            raise Killed
        append_rows(self, name, rows)

    monkeypatch.setattr(RunDir, "append_rows", killed)
    return lambda: monkeypatch.setattr(RunDir, "append_rows", append_rows)
