"""The distinct values of integer arrays are np.unique's, value for value and dtype for dtype."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sos_mj.distinct import distinct, distinct_cells

INT_ARRAYS = st.sampled_from([np.int8, np.int32, np.int64, np.uint16, np.intp, np.bool_]).flatmap(
    lambda dtype: hnp.arrays(
        dtype,
        st.integers(0, 300),
        elements=st.booleans()
        if dtype is np.bool_
        else st.integers(-50 * (dtype != np.uint16), 50),
    )
)


@given(INT_ARRAYS)
def test_distinct_is_np_unique(values):
    got, want = distinct(values), np.unique(values)
    assert got.dtype == want.dtype
    np.testing.assert_array_equal(got, want)


CELL_ARRAYS = st.sampled_from([np.int16, np.int64, np.intp, np.uint32, np.uint64]).flatmap(
    lambda dtype: hnp.arrays(
        dtype,
        st.tuples(st.integers(0, 300), st.just(2)),
        elements=st.integers(0 if np.dtype(dtype).kind == "u" else -40, 40),
    )
)


@given(CELL_ARRAYS)
def test_distinct_cells_is_np_unique_over_rows(cells):
    got, want = distinct_cells(cells), np.unique(cells, axis=0)
    assert got.dtype == want.dtype and got.shape == want.shape
    np.testing.assert_array_equal(got, want)


def test_the_cells_of_a_map_keep_their_dtype_and_order():
    rng = np.random.default_rng(0)
    cells = np.stack([rng.integers(0, 400, 5000), rng.integers(0, 600, 5000)], -1).astype(np.intp)
    np.testing.assert_array_equal(distinct_cells(cells), np.unique(cells, axis=0))
    flat = np.ravel_multi_index((cells[:, 0], cells[:, 1]), (400, 600))
    np.testing.assert_array_equal(distinct(flat), np.unique(flat))


def test_floats_are_refused_rather_than_answered_without_nans_rule():
    with pytest.raises(TypeError, match="integers"):
        distinct(np.array([1.0, np.nan]))
    with pytest.raises(TypeError, match="integer cells"):
        distinct_cells(np.zeros((3, 2)))
