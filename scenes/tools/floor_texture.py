#!/usr/bin/env python3
"""Writes scenes/textures/floor.png, the stone-tile floor of scenes/env-glass.ron, made here and free
of third-party data: 128x128 8-bit sRGB RGB, 4x4 square tiles in light warm greys (each tile its own
shade and a gentle diagonal shading, from a fixed hash, so the file is the same on every run) with
dark grout lines 2 pixels wide.

Standard library only; run from anywhere: python3 scenes/tools/floor_texture.py
"""
import os

from textured_assets import png  # the same minimal PNG writer

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.dirname(HERE)
SIZE = 128
TILE = 32


def hash01(i, j, salt):
    """A fixed pseudo-random number in [0, 1) for tile (i, j)."""
    h = (i * 73856093) ^ (j * 19349663) ^ (salt * 83492791)
    h = (h * 2654435761) & 0xFFFFFFFF
    return ((h >> 8) & 0xFFFF) / 65536.0


def texel(x, y):
    if x % TILE in (0, TILE - 1) or y % TILE in (0, TILE - 1):
        return [96, 92, 88]
    i, j = x // TILE, y // TILE
    shade = 0.86 + 0.12 * hash01(i, j, 1)
    # A gentle diagonal shading within the tile, its direction from the hash.
    u, v = (x % TILE) / TILE, (y % TILE) / TILE
    slope = 0.06 * (hash01(i, j, 2) - 0.5)
    shade += slope * (u + v - 1.0)
    warm = 4 * hash01(i, j, 3)
    base = (222 + warm, 214 + warm / 2, 200)
    return [max(0, min(255, int(round(c * shade)))) for c in base]


def tiles():
    return [[c for x in range(SIZE) for c in texel(x, y)] for y in range(SIZE)]


if __name__ == "__main__":
    png(os.path.join(SCENES, "textures", "floor.png"), SIZE, SIZE, tiles())
