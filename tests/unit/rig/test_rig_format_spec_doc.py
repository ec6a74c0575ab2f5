"""docs/rig-format.md is the contract: its tables and its example config are checked against the code."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from inerter.config import ConfigNode
from inerter.rig.format import CHANNELS, MODES, SCHEMA, SWEEPS
from inerter.rig.importer import _channel_map, _setups, _static

DOC = Path(__file__).resolve().parents[3] / "docs" / "rig-format.md"


@pytest.fixture(scope="module")
def doc() -> str:
    return DOC.read_text(encoding="utf-8")


def test_channel_table_matches_code(doc):
    rows = re.findall(r"^\| `(\w+)_X` \| `([^`]+)` \|", doc, flags=re.M)
    assert dict(rows) == CHANNELS


def test_schema_modes_phasing_and_sweep_match_code(doc):
    assert f'`"{SCHEMA}"`' in doc and all(f'`"{s}"`' in doc for s in SWEEPS)
    phasing = dict(re.findall(r"(heave|pitch|roll|warp) `([+-]{4})`", doc))
    assert phasing == {m: "".join("+" if p > 0 else "-" for p in v) for m, v in MODES.items()}


def test_example_import_config_is_valid(doc):
    block = re.search(r"## `inerter rig import.*?```yaml\n(.*?)```", doc, flags=re.S).group(1)
    cfg = yaml.safe_load(block)
    node = ConfigNode(cfg, "docs/rig-format.md")
    ch = node.sub("channels")
    maps = {q: _channel_map(ch.sub(q), q) for q in CHANNELS}
    ch.done()
    # 100 mV/g with a 2.5 V bias: 2600 mV reads 1 g
    assert maps["body_acc"].factor[0] * (2600.0 - maps["body_acc"].offset[0]) == pytest.approx(9.80665)
    assert maps["strut_disp"].factor.tolist() == [-1e-3] * 4
    _static(node.sub("static"))
    assert set(_setups(node.sub("setups"))) == {"soft", "inerter60"}
