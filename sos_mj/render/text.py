"""Text burnt into video frames: FreeType glyphs through matplotlib's ``ft2font``.

:func:`burn_text` draws lines of monospace text on a translucent dark panel in
a frame's corner. One string is rasterised in about a millisecond; bitmaps are
cached, so a label that repeats frame after frame (the UAV state) costs nothing.
"""

from __future__ import annotations

import functools

import numpy as np


@functools.lru_cache(maxsize=1)
def _font_path() -> str:
    from matplotlib import font_manager

    return font_manager.findfont("DejaVu Sans Mono")


@functools.lru_cache(maxsize=4)
def _font(size_px: int):
    from matplotlib.ft2font import FT2Font

    font = FT2Font(_font_path())
    font.set_size(size_px, 72)  # at 72 dpi one point is one pixel
    return font


@functools.lru_cache(maxsize=256)
def text_bitmap(text: str, size_px: int = 14) -> np.ndarray:
    """Coverage (h, w) float32 in [0, 1] of ``text`` set in ``size_px`` px monospace."""
    font = _font(size_px)
    font.set_text(text, 0.0)
    font.draw_glyphs_to_bitmap(antialiased=True)
    image = np.asarray(font.get_image(), dtype=np.float32) / 255.0
    image.setflags(write=False)
    return image


def burn_text(
    frame: np.ndarray,
    lines: list[str],
    size_px: int = 14,
    corner: tuple[int, int] = (6, 6),
    color: tuple[int, int, int] = (255, 255, 255),
    panel_alpha: float = 0.55,
) -> np.ndarray:
    """Draw ``lines`` top-left at ``corner`` (x, y) px on a dark panel, in place.

    frame: (h, w, 3) uint8; returns it. Lines that do not fit are clipped.
    """
    lines = [line for line in lines if line]
    if not lines:
        return frame
    bitmaps = [text_bitmap(line, size_px) for line in lines]
    pad, gap = 4, max(2, size_px // 4)
    line_h = max(b.shape[0] for b in bitmaps)
    x0, y0 = corner
    h = pad * 2 + len(bitmaps) * line_h + (len(bitmaps) - 1) * gap
    w = pad * 2 + max(b.shape[1] for b in bitmaps)
    _blend(frame, y0, x0, np.full((h, w), panel_alpha, np.float32), (0, 0, 0))
    for i, bitmap in enumerate(bitmaps):
        _blend(frame, y0 + pad + i * (line_h + gap), x0 + pad, bitmap, color)
    return frame


def _blend(frame: np.ndarray, y: int, x: int, alpha: np.ndarray, color) -> None:
    """Blend ``color`` into ``frame`` at (y, x) with coverage ``alpha`` (h, w), clipped."""
    fh, fw = frame.shape[:2]
    h, w = min(alpha.shape[0], fh - y), min(alpha.shape[1], fw - x)
    if h <= 0 or w <= 0:
        return
    a = alpha[:h, :w, None]
    region = frame[y : y + h, x : x + w].astype(np.float32)
    region += a * (np.asarray(color, np.float32) - region)
    frame[y : y + h, x : x + w] = np.clip(region + 0.5, 0, 255).astype(np.uint8)
