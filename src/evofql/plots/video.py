"""Write frames to an MP4 (H.264) or animated GIF, streamed through the ffmpeg that the
``imageio-ffmpeg`` wheel ships, so no frame is kept in memory.

The file appears only when the writer is closed without an error: frames go to a temporary
file beside it, renamed at the end, so a failed replay leaves no half video.
"""

from __future__ import annotations

import os
from pathlib import Path
from types import TracebackType

import numpy as np

VIDEO_SUFFIXES = (".mp4", ".gif")
GIF_WIDTH_PX = 480
"""GIFs are scaled down to this width (a GIF frame costs far more bytes than an H.264 one)."""


class VideoWriter:
    """A context manager that takes uint8 RGB frames of one size with :meth:`add`.

    Parameters
    ----------
    path : Path
        ``.mp4`` or ``.gif``.
    fps : float
        Frames per second of the video.
    """

    def __init__(self, path: Path, *, fps: float):
        self.path = Path(path)
        if self.path.suffix.lower() not in VIDEO_SUFFIXES:
            raise ValueError(f"{self.path}: the video must end in .mp4 or .gif")
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        self.fps = fps
        self.num_frames = 0
        self._partial = self.path.with_name(f".{self.path.stem}.partial{self.path.suffix}")
        self._encoder = None

    def __enter__(self) -> VideoWriter:
        return self

    def _open(self, size: tuple[int, int]):
        try:
            import imageio_ffmpeg
        except ImportError:
            raise ImportError("writing videos needs imageio-ffmpeg: pip install "
                              "'evofql[video]'") from None
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.suffix.lower() == ".gif":
            palette = (f"scale={GIF_WIDTH_PX}:-2:flags=lanczos,split[a][b];"
                       "[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1")
            options = {"codec": "gif", "pix_fmt_out": "pal8", "output_params": ["-vf", palette]}
        else:
            options = {"codec": "libx264", "pix_fmt_out": "yuv420p"}
        encoder = imageio_ffmpeg.write_frames(str(self._partial), size, fps=self.fps,
                                              macro_block_size=1, ffmpeg_log_level="error",
                                              **options)
        encoder.send(None)
        return encoder

    def add(self, frame: np.ndarray) -> None:
        """Append one frame, uint8 of shape (height, width, 3), height and width even."""
        height, width = frame.shape[:2]
        if self._encoder is None:
            if height % 2 or width % 2:
                raise ValueError(f"frames must have an even size, got {width}x{height}")
            self._size = (width, height)
            self._encoder = self._open(self._size)
        elif (width, height) != self._size:
            raise ValueError(f"frame of {width}x{height} in a video of "
                             f"{self._size[0]}x{self._size[1]}")
        self._encoder.send(np.ascontiguousarray(frame, dtype=np.uint8))
        self.num_frames += 1

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> None:
        if self._encoder is not None:
            self._encoder.close()
        if kind is None and self.num_frames:
            os.replace(self._partial, self.path)
        else:
            self._partial.unlink(missing_ok=True)
