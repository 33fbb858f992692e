"""Read Snakemake's HTML report as a reader does: in a real browser (headless Chromium).

Opens the report, clicks through every category and subcategory of the menu and opens
every result with its view ("eye") button, checking that each shows its content (an
image, or an HTML page such as a rendered table) and that the browser console stays free
of errors. The one warning Snakemake's own template always prints (Tailwind's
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


def _driver():
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    opts = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,1000"):
        opts.add_argument(a)
    opts.binary_location = _first(CHROMIUM)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(_first(DRIVER) or shutil.which("chromedriver")), options=opts)


def _click_text(d, text: str) -> None:
    from selenium.webdriver.common.by import By

    links = [a for a in d.find_elements(By.CSS_SELECTOR, "nav a") if a.text.strip() == text]
    if not links:
        raise LookupError(text)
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
        for cat in w.categories:
            d.get(url)  # once per category (the page is large); subcategories via the breadcrumb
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


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m pipeline.reporting.browser REPORT_HTML", file=sys.stderr)
        return 2
    if not browser_available():
        print("report_browser: needs chromium, chromium-driver (apt) and selenium (pip)", file=sys.stderr)
        return 2
    w = walk_report(args[0])
    for p in w.problems:
        print(p)
    print(f"[report_browser] {len(w.categories)} categories, {len(w.opened)} results opened, "
          f"{len(w.problems)} problems")
    return 1 if w.problems or not w.opened else 0


if __name__ == "__main__":
    sys.exit(main())
