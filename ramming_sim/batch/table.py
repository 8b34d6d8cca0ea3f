"""The sweep table: JSON (every campaign in full) and CSV (one row per case).

CSV columns: ``case``, ``thickness_m`` (empty on a thickness profile),
``thrust_kN_per_m``, one column per varied parameter (its dotted name),
``avg_penetration_m`` (rams 2..n, as the
campaign reports it), ``avg_max_pitch_deg``, ``penetration_m_ram2`` ..
``penetration_m_ramN`` (ram 1 has no previous arrival, so no penetration),
``timed_out_rams`` and ``error`` (empty unless the case was unstable).
"""

import csv
import json
import os

from .montecarlo import spread


def monte_carlo_spread(rows):
    """Spread (mean, SD, percentiles) of the campaign averages over the samples."""
    return {key: spread([row[key] for row in rows])
            for key in ('avg_penetration_m', 'avg_max_pitch_deg')}


def csv_header(rows, rams):
    varied = sorted({name for row in rows for name in row['values']} - {'ice.thickness'})
    return (['case', 'thickness_m', 'thrust_kN_per_m'] + varied
            + ['avg_penetration_m', 'avg_max_pitch_deg']
            + [f'penetration_m_ram{k}' for k in range(2, rams + 1)]
            + ['timed_out_rams', 'error'])


def csv_row(row, header):
    penetration = {f"penetration_m_ram{r['index']}": r['penetration_m'] for r in row['rams']}
    fields = {**row, **row['values'], **penetration,
              'timed_out_rams': sum(r['timed_out'] for r in row['rams'])}
    return ['' if fields.get(name) is None else fields[name] for name in header]


def table_paths(prefix):
    """The JSON and CSV paths of ``--out PREFIX``; a PREFIX that ends in ``.json`` or
    ``.csv`` names one of the two (``--out sweep.json``: sweep.json and sweep.csv)."""
    stem, extension = os.path.splitext(prefix)
    if extension not in ('.json', '.csv'):
        stem = prefix
    return f'{stem}.json', f'{stem}.csv'


def write_table(prefix, document, rams):
    """``PREFIX.json`` (``document`` as is) and ``PREFIX.csv``; returns both paths."""
    rows = document['cases']
    json_path, csv_path = table_paths(prefix)
    with open(json_path, 'w', encoding='utf-8') as stream:
        json.dump(document, stream, indent=1)
        stream.write('\n')
    header = csv_header(rows, rams)
    with open(csv_path, 'w', newline='', encoding='utf-8') as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        writer.writerows(csv_row(row, header) for row in rows)
    return json_path, csv_path
