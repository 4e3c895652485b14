"""What the run-folder checkers share: a state file read as its header
(# key = value) and its rows, and failures gathered then reported at once."""
import csv
import sys


def state(path):
    """(header dict, rows as dicts) of a polydem state file."""
    meta, rows = {}, []
    with open(path) as f:
        for line in f:
            if line.startswith("# ") and " = " in line:
                k, v = line[2:].strip().split(" = ", 1)
                meta[k] = v
            elif not line.startswith("#"):
                rows.append(line)
    return meta, list(csv.DictReader(rows))


class Failures(list):
    def check(self, ok, what):
        if not ok:
            self.append(what)

    def report(self):
        """Prints the first failures and exits 1 when there are any."""
        if self:
            for f in self[:20]:
                print("FAIL:", f)
            sys.exit(1)
