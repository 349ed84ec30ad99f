#!/usr/bin/python3
"""Read one output time of an alesph run written with G - Output/Format =
hdf5 (ours, not from the paper) into numpy arrays.

A run directory holds solution.xdmf, the time series, and one
solution_NNNN.h5 per output time (the layout of deal.II's
DataOutBase::write_hdf5_parallel: the datasets 'nodes', the particles'
current positions, n x 3; 'cells', the vertex numbers; and one dataset per
field, n x 3 for the vectors displacement, velocity, material_velocity and
material_displacement, n x 1 for the scalars).
The particles are in rank order, not sorted: use 'particle_id' to match
them across times or runs.

From Python (scripts/ on sys.path):
    from read_hdf5 import read_hdf5, output_times
    time, data = read_hdf5('alesph-output')          # the last time
    time, data = read_hdf5('alesph-output', index=0) # the first
    time, data = read_hdf5('alesph-output', time=1e-3)  # the nearest
    data['points'], data['velocity'], data['particle_id'], ...
Scalars come as 1-d arrays (n), vectors as n x 3. A .h5 file can be given
instead of the directory (its time is then None).

From the shell:
    scripts/read_hdf5.py RUN_DIR --list         # the times and the fields
    scripts/read_hdf5.py RUN_DIR [--index K | --time T]  # a summary
Needs h5py (Debian's python3-h5py) and numpy."""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np


def output_times(run_dir):
    """[(time, h5 file path)] of solution.xdmf in @p run_dir, in order."""
    xdmf = os.path.join(run_dir, 'solution.xdmf')
    root = ET.parse(xdmf).getroot()
    times = []
    for grid in root.iter('Grid'):
        if grid.get('GridType') != 'Uniform':
            continue
        time = float(grid.find('Time').get('Value'))
        item = grid.find('Geometry').find('DataItem').text.strip()
        h5 = item.split(':')[0]
        times.append((time, os.path.join(run_dir, h5)))
    return times


def read_file(h5_file):
    """{'points': n x 3, field: n or n x 3} of one .h5 file."""
    import h5py
    data = {}
    with h5py.File(h5_file, 'r') as f:
        for name in f:
            if name == 'cells':
                continue
            a = np.array(f[name])
            if a.ndim == 2 and a.shape[1] == 1:
                a = a[:, 0]
            data['points' if name == 'nodes' else name] = a
    return data


def read_hdf5(path, index=None, time=None):
    """(time, {'points': ..., field: ...}) of one output time of the run in
    directory @p path: the one numbered @p index in solution.xdmf
    (negative from the end), or the one nearest to @p time, or else the
    last. @p path may be a .h5 file (time None)."""
    if os.path.isfile(path):
        return None, read_file(path)
    times = output_times(path)
    if not times:
        raise ValueError(path + '/solution.xdmf names no output time')
    if time is not None:
        k = int(np.argmin([abs(t - time) for t, _ in times]))
    else:
        k = -1 if index is None else index
    t, h5 = times[k]
    return t, read_file(h5)


def main():
    parser = argparse.ArgumentParser(
        description='Read one output time of an alesph HDF5 run '
        '(G - Output/Format = hdf5).')
    parser.add_argument('path', help='run directory (with solution.xdmf) '
                        'or one solution_NNNN.h5')
    parser.add_argument('--list', action='store_true',
                        help='list the output times and the fields')
    parser.add_argument('--index', type=int, default=None,
                        help='output number in solution.xdmf (-1: last)')
    parser.add_argument('--time', type=float, default=None,
                        help='the output time nearest to this [s]')
    args = parser.parse_args()
    if args.list and os.path.isdir(args.path):
        for k, (t, h5) in enumerate(output_times(args.path)):
            print('%4d  t = %.9g s  %s' % (k, t, os.path.basename(h5)))
    t, data = read_hdf5(args.path, args.index, args.time)
    print('time: %s s' % ('unknown' if t is None else '%.9g' % t))
    for name, a in data.items():
        if args.list:
            print('%-24s %s' % (name, 'x'.join(str(s) for s in a.shape)))
        else:
            print('%-24s %-10s min %.6g max %.6g' %
                  (name, 'x'.join(str(s) for s in a.shape), a.min(), a.max()))


if __name__ == '__main__':
    sys.exit(main())
