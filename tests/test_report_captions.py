"""Every figure caption renders for the full and the smoke config, in plain words: no
Python list or dict text ("['ur5e']", "{'d1': [100, 600]}") reaches a reader."""
import re
from pathlib import Path

import pytest

from pipeline.core.config import ROOT
from pipeline.workflow.precheck import load_config
from pipeline.reporting.pdf import render_rst

CAPTIONS = sorted((ROOT / "pipeline" / "reporting" / "captions").glob("*.rst"))


def test_the_captions_are_found():
    assert len(CAPTIONS) > 40  # an empty glob would skip every caption test silently
RAW_PYTHON = re.compile(r"\[\s*['\"\d-]|\{\s*'|'\s*\]|\]\s*\]")
CONFIGS = {"full": ["config/config.yaml"], "smoke": ["config/config.yaml", "config/smoke.yaml"]}


@pytest.fixture(scope="module", params=list(CONFIGS))
def config(request):
    return load_config(*(ROOT / f for f in CONFIGS[request.param]))


@pytest.mark.parametrize("caption", CAPTIONS, ids=lambda p: p.stem)
def test_caption_renders_without_python_objects(caption: Path, config):
    text = caption.read_text()
    wildcards = {w: "apple6" for w in re.findall(r"snakemake\.wildcards\.(\w+)", text)}
    html = render_rst(text, str(caption), config, wildcards)
    raw = [html[max(0, m.start() - 40):m.end() + 20] for m in RAW_PYTHON.finditer(html)]
    assert not raw, f"{caption.name} prints Python objects: {raw}"
