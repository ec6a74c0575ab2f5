"""The published tyre parameter sets equal the thesis text (tables 5-6 and 5-8).

Reads the thesis from ../shared (skips when it is absent).  b and n are
compared as printed: the presets store the printed numbers in 1/m and s/m.
"""

import re
from pathlib import Path

import pytest

from inerter.model.tyres import TYRE_PARAMETER_SETS

THESIS = Path(__file__).resolve().parents[4] / ".." / "shared" / "seed" / "000_d2f6b5086d13806e.txt"
ORDER = ("a", "b", "k_t0", "d", "n", "c_t0")


@pytest.fixture(scope="module")
def lines():
    if not THESIS.is_file():
        pytest.skip("thesis text not available")
    return THESIS.read_text(encoding="utf-8").splitlines()


def _before(lines, caption):
    end = next(i for i, line in enumerate(lines) if line.strip().startswith(caption))
    return lines[max(0, end - 40):end]


def test_table_5_6(lines):
    block = _before(lines, "Table 5-6: Estimated parameters for tyre model")
    pattern = {"a": r"a \(N/m\)", "b": r"b \(mm", "k_t0": r"k _\{t0\} \(N/m\)", "d": r"d \(Ns/m\)",
               "n": r"n \(s/mm\)", "c_t0": r"c _\{t0\} \(Ns/m\)"}
    front, rear = {}, {}
    for key, pat in pattern.items():
        row = next(line for line in block if re.search(pat, line))
        nums = re.findall(r"\t(\d+)", row)
        front[key], rear[key] = float(nums[-2]), float(nums[-1])
    assert TYRE_PARAMETER_SETS["thesis-table-5-6-front"][1] == front
    assert TYRE_PARAMETER_SETS["thesis-table-5-6-rear"][1] == rear


def test_table_5_8(lines):
    block = _before(lines, "Table 5-8: Tyre elastic properties used in validation process")
    nums = [float(m.group(1)) for line in block
            if (m := re.fullmatch(r"\s*(\d+) (?:N/m|mm\^\{-1\}|Ns/m|s/mm)\s*", line))]
    assert len(nums) == 12
    assert TYRE_PARAMETER_SETS["thesis-table-5-8-front"][1] == dict(zip(ORDER, nums[:6], strict=True))
    assert TYRE_PARAMETER_SETS["thesis-table-5-8-rear"][1] == dict(zip(ORDER, nums[6:], strict=True))
