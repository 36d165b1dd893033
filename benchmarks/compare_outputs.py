"""sha256 of each output's data, to show that a refactoring changed no result.

PNG files are hashed as bytes; Parquet tables without their file metadata and
without the content-key columns (``*_key``), which hash the source code and so
change with any edit of it. Writes {relative path: sha256} as JSON; with a
second JSON file, compares the two and exits 1 if any output differs.

    python benchmarks/compare_outputs.py results before.json
    python benchmarks/compare_outputs.py results after.json before.json
"""
import hashlib
import json
import sys
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq



def digest(p):
    if p.suffix == '.png':
        return hashlib.sha256(p.read_bytes()).hexdigest()
    t = pq.read_table(p).replace_schema_metadata(None)
    t = t.drop_columns([c for c in t.column_names if c.endswith('_key')])  # content keys hash the code
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, t.schema) as w:
        w.write_table(t)
    return hashlib.sha256(sink.getvalue().to_pybytes()).hexdigest()


root = Path(sys.argv[1])
out = {str(p.relative_to(root)): digest(p) for p in sorted(root.rglob('*')) if p.suffix in ('.png', '.parquet') and 'store' not in p.parts}
json.dump(out, open(sys.argv[2], 'w'), indent=0)
print(len(out), 'outputs hashed')
if len(sys.argv) > 3:
    ref = json.load(open(sys.argv[3]))
    differ = sorted(k for k in set(ref) | set(out) if ref.get(k) != out.get(k))
    print(f"{len(out)} outputs against {len(ref)}: " + (f"{len(differ)} differ: {differ}" if differ else "all identical"))
    sys.exit(1 if differ else 0)
