#!/usr/bin/python3
"""Prints the rows of a campaign store that do not depend on what ran them or
when: every column but wall_s, resumed, host and updated, sorted by hash.
Two stores of the same campaign are the same when this prints the same.

    campaign_rows.py DIR/campaign.sqlite
"""
import sqlite3
import sys

VARYING = {"wall_s", "resumed", "host", "updated"}

db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
cols = [r[1] for r in db.execute("PRAGMA table_info(samples)") if r[1] not in VARYING]
q = "SELECT " + ", ".join(f'"{c}"' for c in cols) + " FROM samples ORDER BY hash"
print("\t".join(cols))
for row in db.execute(q):
    print("\t".join(repr(v) for v in row))
