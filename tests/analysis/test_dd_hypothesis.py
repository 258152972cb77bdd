"""The Dubuc-Deslauriers table (analysis.dd_hypothesis): k = 0 against the known 2n-point exponents,
each cell's certificate label, and the per-row verdict."""

import pytest

from subdivstudio.analysis import dd_hypothesis as dd

# Hölder exponents of the 2n-point Dubuc-Deslauriers schemes (k = 0): 4-point 2 (Dubuc, Daubechies-
# Lagarias), 6-point 2.830075 = 3 - log2(9/8) (Daubechies-Lagarias, "Two-scale difference equations II", 1992)
KNOWN_K0 = {2: 2.0, 3: 2.830075}


@pytest.mark.parametrize("n", [2, 3])
def test_k0_cells_are_the_known_dubuc_deslauriers_exponents(n):
    c = dd.cell(n, 0, exact_max_dimension=8)
    assert c.certificate == dd.VERIFIED
    assert c.lower - 1e-6 <= KNOWN_K0[n] <= c.upper + 1e-6
    assert c.upper - c.lower < 1e-9


def test_a_large_cell_is_labelled_numerical_when_no_exact_check_is_attempted():
    c = dd.cell(3, 2, exact_max_dimension=0)
    assert c.certificate == dd.NUMERICAL and c.lower <= c.upper


def test_the_verdict_compares_intervals():
    cells = [
        dd.Cell(2, 0, 1.9, 2.0, dd.VERIFIED, "", 0),
        dd.Cell(2, 1, 2.6, 2.7, dd.VERIFIED, "", 0),
        dd.Cell(2, 2, 2.65, 2.8, dd.NUMERICAL, "", 0),
    ]
    assert dd.increases(cells) == {2: {0: "increases", 1: "undecided"}}


def test_rows_increase_for_the_first_cells():
    cells = dd.table([2, 3], [0, 1, 2], exact_max_dimension=8)
    assert all(v == "increases" for row in dd.increases(cells).values() for v in row.values())
