"""The report reads its figures' records (smallest font, layout) from their PNG text chunks
without decoding the images (pipeline.reporting.pdf.png_text): the same as Pillow's."""
import json

import matplotlib.pyplot as plt
import numpy as np
from PIL import Image, PngImagePlugin

from pipeline.core.plotting import LAYOUT_KEY, MIN_FONT_KEY, save
from pipeline.reporting.pdf import figure_layout, png_text, print_font_pt


def test_every_chunk_kind_reads_as_pillow_reads_it(tmp_path):
    info = PngImagePlugin.PngInfo()
    info.add_text("plain", "latin-1 text \xe9")
    info.add_text("squeezed", "x" * 2000, zip=True)                 # zTXt
    info.add_itxt("unicode", "\u03c3 = 2.05 deg", lang="en", tkey="s")  # iTXt, uncompressed
    info.add_itxt("unicode_z", "\u0394" * 500, zip=True)            # iTXt, compressed
    path = tmp_path / "chunks.png"
    Image.fromarray(np.zeros((4, 5, 3), np.uint8)).save(path, pnginfo=info)
    with Image.open(path) as im:
        want = dict(im.text)
    assert png_text(path) == want
    assert set(want) == {"plain", "squeezed", "unicode", "unicode_z"}


def test_a_saved_figure_carries_its_records(tmp_path):
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0, 1], label="line")
    ax.set_xlabel("x [m]")
    path = tmp_path / "fig.png"
    save(fig, path)
    text = png_text(path)
    assert float(text[MIN_FONT_KEY]) > 0
    assert figure_layout(path) == json.loads(text[LAYOUT_KEY])
    assert print_font_pt(path, 80.0) is not None


def test_not_a_png_or_no_records(tmp_path):
    bad = tmp_path / "not.png"
    bad.write_bytes(b"GIF89a")
    assert png_text(bad) == {}
    bare = tmp_path / "bare.png"
    Image.fromarray(np.zeros((2, 2), np.uint8)).save(bare)
    assert png_text(bare) == {} and figure_layout(bare) is None and print_font_pt(bare, 50.0) is None
