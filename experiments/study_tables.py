"""What the studies' table.py scripts share (standard library only): the 95% interval over seeds
and files written whole or not at all (each to OUT/NAME.partial, then renamed)."""
import csv
import math
import os
import statistics

# Student's t at 95%, two-sided, by degrees of freedom (1.96 past the table).
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}


def interval(xs):
    """The mean and the half-width of its 95% interval over seeds (None with one seed)."""
    if not xs:
        return None, None
    m = statistics.fmean(xs)
    if len(xs) < 2:
        return m, None
    return m, T95.get(len(xs) - 1, 1.96) * statistics.stdev(xs) / math.sqrt(len(xs))


def interval_text(xs, digits=2):
    """XS's mean with the half-width of its 95% interval over seeds, as 'm ± h' ('m' with one seed,
    '' with none)."""
    m, h = interval(xs)
    if m is None:
        return ''
    return f'{m:.{digits}f}' + ('' if h is None else f' ± {h:.{digits}f}')


def write_csv(out, name, fields, rows):
    """OUT/NAME with a header of FIELDS and one line per dict of ROWS."""
    path = os.path.join(out, name)
    with open(path + '.partial', 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    os.replace(path + '.partial', path)


def write_text(out, name, lines):
    """OUT/NAME holding LINES, one a line."""
    path = os.path.join(out, name)
    with open(path + '.partial', 'w') as f:
        f.write('\n'.join(lines) + '\n')
    os.replace(path + '.partial', path)
