"""Sensing and pictures: camera perception, offscreen rendering, video."""
