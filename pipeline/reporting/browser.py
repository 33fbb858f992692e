"""Read Snakemake's HTML report as a reader does: in a real browser (headless Chromium).

Opens the report, clicks through every category and subcategory of the menu and opens
every result with its view ("eye") button, checking that each shows its content (an
image, or an HTML page such as a rendered table) and that the browser console stays free
of errors; opens the front page at 1400 x 1000 and 800 x 600 and finds its title on screen
(:func:`front_page_problems`); plays every designed arm's 3-D view (:func:`viewer_problems`). The one warning Snakemake's own template always prints (Tailwind's
"should not be used in production") is not counted.

    python -m pipeline.reporting.browser results/<run>/report/report.html

Needs the Debian packages ``chromium`` and ``chromium-driver`` and the PyPI package
``selenium`` (bin/system-deps and the ``test`` extra install them).
"""
from __future__ import annotations

import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

CHROMIUM = ("/usr/bin/chromium", "/usr/bin/chromium-browser")
DRIVER = ("/usr/bin/chromedriver", "/usr/lib/chromium/chromedriver")
ALLOWED_CONSOLE = ("cdn.tailwindcss.com should not be used in production",)


@dataclass
class Walk:
    """What a walk through the report saw."""

    categories: list[str] = field(default_factory=list)
    opened: list[str] = field(default_factory=list)       # "category / subcategory / row label"
    problems: list[str] = field(default_factory=list)
    console: list[str] = field(default_factory=list)      # console messages that count as errors


def _first(paths: tuple[str, ...]) -> str | None:
    return next((p for p in paths if Path(p).exists()), None)


def browser_available() -> bool:
    """Chromium, its driver and selenium are installed."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return False
    return bool(_first(CHROMIUM) and (_first(DRIVER) or shutil.which("chromedriver")))


def _driver(size: tuple[int, int] = (1400, 1000)):
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    opts = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              f"--window-size={size[0]},{size[1]}", "--allow-file-access-from-files"):
        opts.add_argument(a)
    opts.binary_location = _first(CHROMIUM)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(_first(DRIVER) or shutil.which("chromedriver")), options=opts)


def _click_text(d, text: str) -> None:
    from selenium.webdriver.common.by import By

    from selenium.common.exceptions import ElementClickInterceptedException

    links = [a for a in d.find_elements(By.CSS_SELECTOR, "nav a") if a.text.strip() == text]
    if not links:
        raise LookupError(text)
    # scrolled to the middle of the menu first, as a reader scrolls a long menu (many studies,
    # cases and sweeps): at its top edge another row of the menu can take the click
    d.execute_script("arguments[0].scrollIntoView({block: 'center'});", links[0])
    try:
        links[0].click()
    except ElementClickInterceptedException:
        time.sleep(0.3)  # the menu still moving: once more, after it settles
        d.execute_script("arguments[0].scrollIntoView({block: 'center'});", links[0])
        links[0].click()
    time.sleep(0.15)


def _content_shown(d) -> bool:
    # The result view: an <img> or an <iframe>/<embed> holding the result's data URI.
    return bool(d.execute_script(
        "return [...document.querySelectorAll('img, iframe, embed, object')].some("
        "e => { const s = e.src || e.data || ''; const r = e.getBoundingClientRect();"
        " return s.startsWith('data:') && !e.closest('nav') && r.width > 50 && r.height > 50; })"))


def walk_report(html: str | Path, timeout_s: float = 5.0) -> Walk:
    """Open every category, subcategory and result of the report at ``html``."""
    from selenium.webdriver.common.by import By

    w = Walk()
    url = Path(html).resolve().as_uri()
    d = _driver()
    try:
        d.get(url)
        time.sleep(1.0)
        cats = d.execute_script("return categories")
        w.categories = sorted(cats)
        for k, cat in enumerate(w.categories):
            # back to the top menu by its breadcrumb, as a reader goes (loading the 34 MB page
            # again took 3 s a category); from a fresh page where that link is missing
            if k:
                try:
                    _click_text(d, "Results")
                except LookupError:
                    d.get(url)
                    time.sleep(0.5)
            for sub in sorted(cats[cat]):
                for attempt in range(2):  # via the breadcrumb; else from a fresh page
                    try:
                        _click_text(d, cat if len(cats) > 1 else "Results")  # single-category menu
                        if len(cats[cat]) > 1:  # a single subcategory's results show directly
                            _click_text(d, sub)
                        break
                    except LookupError as e:
                        missing = str(e)
                        d.get(url)
                        time.sleep(0.5)
                else:
                    w.problems.append(f"{cat} / {sub}: menu entry '{missing}' not found")
                    continue
                n = len(d.find_elements(By.CSS_SELECTOR, "nav a[iconname='eye']"))
                if n != len(cats[cat][sub]):
                    w.problems.append(f"{cat} / {sub}: {n} view buttons for {len(cats[cat][sub])} results")
                for i in range(n):
                    row = d.find_elements(By.CSS_SELECTOR, "nav tbody tr")[i]
                    label = " ".join(c.text for c in row.find_elements(By.TAG_NAME, "td")).strip()
                    row.find_element(By.CSS_SELECTOR, "a[iconname='eye']").click()
                    t0 = time.time()
                    while not _content_shown(d) and time.time() - t0 < timeout_s:
                        time.sleep(0.1)
                    where = f"{cat} / {sub} / {label or f'row {i + 1}'}"
                    if _content_shown(d):
                        w.opened.append(where)
                    else:
                        w.problems.append(f"{where}: nothing shown after clicking its view button")
        for entry in d.get_log("browser"):
            msg = entry.get("message", "")
            if entry.get("level") in ("SEVERE", "WARNING") and not any(a in msg for a in ALLOWED_CONSOLE):
                w.console.append(f"{entry['level']}: {msg[:300]}")
    finally:
        d.quit()
    w.problems += [f"console: {c}" for c in w.console]
    return w


def _console_errors(d) -> list[str]:
    return [f"{e['level']}: {e.get('message', '')[:300]}" for e in d.get_log("browser")
            if e.get("level") in ("SEVERE", "WARNING") and not any(a in e.get("message", "") for a in ALLOWED_CONSOLE)]


WINDOW_SIZES = ((1400, 1000), (800, 600))
FRONT_TITLE = "Agricultural robot arm design workflow"  # the heading of pipeline/reporting/workflow.rst

_FIND_TITLE = """
const want = arguments[0];
window.scrollTo(0, 0);
for (const el of document.querySelectorAll('*')) {
  if (el.scrollHeight > el.clientHeight + 1) { el.scrollTop = 0; }
}
const hits = [...document.querySelectorAll('h1, h2, h3, p, div, span')].filter(
  e => e.childElementCount === 0 && e.textContent.trim() === want);
if (!hits.length) return null;
const r = hits[0].getBoundingClientRect();
return {top: r.top, bottom: r.bottom, left: r.left, right: r.right, height: window.innerHeight,
        width: window.innerWidth};
"""

_WIDE_TABLES = """
const out = [];
for (const t of document.querySelectorAll('table')) {
  const box = t.parentElement; if (!box || !t.offsetWidth) continue;
  if (t.getBoundingClientRect().width > box.getBoundingClientRect().width + 2)
    out.push((t.className || 'table') + ' ' + Math.round(t.getBoundingClientRect().width) + ' px in '
             + Math.round(box.getBoundingClientRect().width) + ' px');
}
return out;
"""


def front_page_problems(html: str | Path, title: str = FRONT_TITLE,
                        sizes: tuple[tuple[int, int], ...] = WINDOW_SIZES) -> list[str]:
    """The HTML report's front page at each window size: scrolled to the top, its title must be
    on screen (a vertically centred box taller than the window cuts its top off), and no
    front-page table may be wider than the column that holds it."""
    problems = []
    url = Path(html).resolve().as_uri()
    for w, h in sizes:
        d = _driver((w, h))
        try:
            d.get(url)
            time.sleep(1.0)
            r = d.execute_script(_FIND_TITLE, title)
            if r is None:
                problems.append(f"{w}x{h}: title '{title}' not found on the front page")
            elif r["top"] < 0 or r["bottom"] > r["height"] or r["right"] <= 0 or r["left"] >= r["width"]:
                problems.append(f"{w}x{h}: title '{title}' not on screen at the top of the page "
                                f"(at {r['top']:.0f}-{r['bottom']:.0f} px of a {r['height']} px window)")
            problems += [f"{w}x{h}: front-page table wider than its column: {t}" for t in d.execute_script(_WIDE_TABLES)]
            problems += [f"{w}x{h}: console: {c}" for c in _console_errors(d)]
        finally:
            d.quit()
    return problems


def _poll(d, script: str, done, timeout_s: float, step_s: float = 0.05):
    """``script``'s value once ``done(value)``, or its last value after ``timeout_s``."""
    t0 = time.time()
    while True:
        v = d.execute_script(script)
        if done(v) or time.time() - t0 >= timeout_s:
            return v
        time.sleep(step_s)


def viewer_problems(pages: list[str | Path], wait_s: float = 2.4) -> list[str]:
    """Each 3-D view (pipeline/arms/designs.py) in headless Chromium: it draws on its canvas
    (within ``wait_s``), plays (the frame advances by itself within ``wait_s`` more; a view of one
    frame, a design without a motion, has nothing to play) and leaves the console free of errors."""
    problems = []
    if not pages:
        return problems
    state = "return window.viewerState || null"
    d = _driver()
    try:
        for page in pages:
            d.get(Path(page).resolve().as_uri())
            a = _poll(d, state, lambda v: bool(v and v.get("drawn")), wait_s)
            b = a if not a or a.get("frames") == 1 else \
                _poll(d, state, lambda v: bool(v) and v["frame"] != a["frame"], wait_s)
            ink = d.execute_script(
                "const c = document.getElementById('view'); if (!c) return 0;"
                "const x = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
                "let n = 0; for (let i = 3; i < x.length; i += 4) if (x[i] > 0) n++; return n;")
            if not a or not a.get("drawn"):
                problems.append(f"{page}: the 3-D view did not draw")
            elif a.get("frames") == 1:
                pass   # a design without a motion (its case reached nothing): one frame, nothing to play
            elif not b or b["frame"] == a["frame"]:
                problems.append(f"{page}: the 3-D view does not play (frame {a['frame']} of {a['frames']} twice)")
            if not ink:
                problems.append(f"{page}: the 3-D view's canvas is empty")
            problems += [f"{page}: console: {c}" for c in _console_errors(d)]
    finally:
        d.quit()
    return problems


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m pipeline.reporting.browser REPORT_HTML", file=sys.stderr)
        return 2
    if not browser_available():
        print("report_browser: needs chromium, chromium-driver (apt) and selenium (pip)", file=sys.stderr)
        return 2
    w = walk_report(args[0])
    views = sorted(Path(args[0]).resolve().parents[1].glob("designs/*/view3d.html"))
    problems = w.problems + front_page_problems(args[0]) + viewer_problems(views)
    for p in problems:
        print(p)
    print(f"[report_browser] {len(w.categories)} categories, {len(w.opened)} results opened, "
          f"front page at {len(WINDOW_SIZES)} window sizes, {len(views)} 3-D views played, {len(problems)} problems")
    return 1 if problems or not w.opened else 0


if __name__ == "__main__":
    sys.exit(main())
