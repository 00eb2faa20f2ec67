"""`write_series` writes the table pandas writes, without importing pandas where the columns are numbers."""

import math

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from bench.run_trial import write_series

ROWS = [
    {"step": i, "time_s": 0.08 * i, "stopped": i % 3 == 0, "gap_m": None if i == 2 else float(i), "nan": math.nan,
     "flag": np.bool_(i % 2), "count": np.int64(i), "x": np.float64(i) / 7}
    for i in range(5)
]


@pytest.mark.parametrize("rows", [
    ROWS,
    [dict(r, name="a") for r in ROWS],  # text: written by pandas
    [ROWS[0], {k: v for k, v in ROWS[1].items() if k != "nan"}],  # a key missing from a row: pandas fills it
    [dict(r, mixed=0.5 if i else 1) for i, r in enumerate(ROWS)],  # ints and floats in one column: float64
    [ROWS[0], dict(reversed(ROWS[1].items()))],  # the same keys in another order: matched by name
    [{"step": i} for i in range(3)],  # one column
])
def test_the_series_reads_back_as_the_pandas_written_one(tmp_path, rows):
    ours, theirs = tmp_path / "ours.parquet", tmp_path / "theirs.parquet"
    write_series(ours, rows)
    pd.DataFrame(rows).to_parquet(theirs, index=False)
    pd.testing.assert_frame_equal(pd.read_parquet(ours), pd.read_parquet(theirs))
    assert pq.read_schema(ours).remove_metadata().equals(pq.read_schema(theirs).remove_metadata())
    assert pq.read_table(ours).to_pylist() == pq.read_table(theirs).to_pylist()  # nulls where pandas has them
