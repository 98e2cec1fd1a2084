#!/usr/bin/python3
"""Rasterise a map geometry description (maps/geometry/*.yaml) into map_server files.

Free rectangles become free cells, ``occupied`` rectangles obstacles inside them,
every unknown cell within ``wall_thickness_m`` of free space a wall, and the rest
stays unknown (grey, as outside the known map in the paper's Figure 8).
"""
import argparse
import glob
import os
import sys

import numpy as np
from scipy import ndimage

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src', 'follower_nav', 'src'))
from follower_nav.map_io import FREE, OCCUPIED, UNKNOWN, OccupancyMap, save_map  # noqa: E402

import yaml  # noqa: E402


def rasterise(geometry):
    resolution = float(geometry['resolution'])
    x0, y0, x1, y1 = (float(v) for v in geometry['bounds'])
    width = int(round((x1 - x0) / resolution))
    height = int(round((y1 - y0) / resolution))
    xs = x0 + (np.arange(width) + 0.5) * resolution
    ys = y0 + (np.arange(height) + 0.5) * resolution
    cx, cy = np.meshgrid(xs, ys)

    def inside(rect):
        rx0, ry0, rx1, ry1 = (float(v) for v in rect)
        return (cx >= rx0) & (cx < rx1) & (cy >= ry0) & (cy < ry1)

    free = np.zeros((height, width), dtype=bool)
    for rect in geometry['free'].values():
        free |= inside(rect)
    blocked = np.zeros_like(free)
    for rect in (geometry.get('occupied') or {}).values():
        blocked |= inside(rect)
    wall_cells = float(geometry['wall_thickness_m']) / resolution
    near_free = ndimage.distance_transform_edt(~free) <= wall_cells
    data = np.full((height, width), UNKNOWN, dtype=np.int8)
    data[near_free] = OCCUPIED
    data[free] = FREE
    data[blocked] = OCCUPIED
    return OccupancyMap(data, resolution, (x0, y0, 0.0))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'maps')
    parser.add_argument('geometry', nargs='*', help='geometry YAML files (default: maps/geometry/*.yaml)')
    parser.add_argument('--out', default=here, help='output folder for NAME.yaml and NAME.pgm')
    args = parser.parse_args()
    files = args.geometry or sorted(glob.glob(os.path.join(here, 'geometry', '*.yaml')))
    for path in files:
        with open(path) as f:
            geometry = yaml.safe_load(f)
        name = os.path.splitext(os.path.basename(path))[0]
        grid = rasterise(geometry)
        save_map(grid, os.path.join(args.out, name + '.yaml'))
        print('%s: %d x %d cells at %.2f m' % (name, grid.width, grid.height, grid.resolution))


if __name__ == '__main__':
    main()
