"""Write frames to an MP4 (H.264), a WebM (VP9: what any Chromium plays, H.264 needing
proprietary codecs) or an animated GIF, streamed through the ffmpeg that the
``imageio-ffmpeg`` wheel ships, so no frame is kept in memory.

The file appears only when the writer is closed without an error: frames go to a temporary
file beside it, renamed at the end, so a failed replay leaves no half video.
"""

from __future__ import annotations

import os
from pathlib import Path
from types import TracebackType

import numpy as np

VIDEO_SUFFIXES = (".mp4", ".webm", ".gif")
GIF_WIDTH_PX = 480
"""GIFs are scaled down to this width by default (a GIF frame costs far more bytes than an
H.264 one)."""


class VideoWriter:
    """A context manager that takes uint8 RGB frames of one size with :meth:`add`.

    Parameters
    ----------
    path : Path
        ``.mp4``, ``.webm`` or ``.gif``.
    fps : float
        Frames per second of the video.
    width_px : int, optional
        Scale the frames to this width (height in proportion, rounded to even); default:
        the frames' own for MP4 and WebM, :data:`GIF_WIDTH_PX` for GIF.
    """

    def __init__(self, path: Path, *, fps: float, width_px: int | None = None):
        self.path = Path(path)
        if self.path.suffix.lower() not in VIDEO_SUFFIXES:
            raise ValueError(f"{self.path}: the video must end in .mp4, .webm or .gif")
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        if width_px is not None and (width_px < 2 or width_px % 2):
            raise ValueError(f"the video's width must be even and >= 2, got {width_px}")
        self.fps = fps
        gif = self.path.suffix.lower() == ".gif"
        self.width_px = width_px or (GIF_WIDTH_PX if gif else None)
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
        scale = "" if self.width_px in (None, size[0]) else \
            f"scale={self.width_px}:-2:flags=lanczos,"
        if self.path.suffix.lower() == ".gif":
            palette = (f"{scale}split[a][b];"
                       "[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1")
            options = {"codec": "gif", "pix_fmt_out": "pal8", "output_params": ["-vf", palette]}
        else:
            codec = "libvpx-vp9" if self.path.suffix.lower() == ".webm" else "libx264"
            rate = ["-crf", "36", "-b:v", "0"] if codec == "libvpx-vp9" else []
            options = {"codec": codec, "pix_fmt_out": "yuv420p",
                       "output_params": rate + (["-vf", scale.rstrip(",")] if scale else [])}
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
