"""The HTML report in a real browser: headless Chromium from the system's packages (``chromium`` and
``chromium-driver``; nothing downloads a browser), driven by Selenium. Each example report (a compare, a G-code
part, a sweep, a loop design, a frequency-response fit, a bend, a magnet, a hole location, a motor sizing, the
hybrid actuator, a tuning) opens with no console error, draws every plot, zooms its first plot when
dragged, prints no label over another and no legend over an axis title, and hides a run (a controller, a
curve) when its legend entry is clicked; a screenshot of each is saved (to ``$AXISLAB_SCREENSHOTS`` when set:
docs/report.md's pictures are taken so). Skipped, with the reason, where no browser is installed."""

import os
import pathlib
import shutil

import pytest

from axislab import examples
from axislab.cli import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
try:
    import selenium  # noqa: F401
except ImportError:  # pragma: no cover - the test extra installs it
    selenium = None

pytestmark = pytest.mark.skipif(
    not (CHROMIUM and DRIVER and selenium),
    reason="needs headless Chromium and its driver (apt-get install chromium chromium-driver) and selenium "
           "(pip install '.[test]')")

PAGES = {"compare-thesis": "compare-thesis.toml", "gcode": "ubc-gcode.toml", "sweep": "sweep-corner.toml",
         "design": "bender-design.toml", "bend": "bend-45.toml", "magnet": "clamp-magnet.toml",
         "locate": "locate-casing.toml", "size": "mit-robot-axis.toml", "size-hybrid": "size-pasch-hybrid.toml",
         "actuator": "hybrid-actuator.toml", "tune": "tune-corner.toml",
         "fit": ("bender-tach-response.csv", "--real-poles", "1", "--complex-poles", "1", "--complex-zeros", "1")}


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    o = webdriver.ChromeOptions()
    o.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1000"):
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service(DRIVER), options=o)
    d.set_page_load_timeout(120)
    yield d
    d.quit()


@pytest.fixture(scope="module", params=list(PAGES))
def page(request, browser, tmp_path_factory):
    name = request.param
    out = tmp_path_factory.mktemp("report") / f"{name}.html"
    example, *options = (PAGES[name],) if isinstance(PAGES[name], str) else PAGES[name]
    assert main(["report", str(examples.path(example)), "-o", str(out), *options]) == 0
    browser.get(out.as_uri())
    browser.get_log("browser")          # (read once so that the test below sees this page's entries only)
    return name, browser


def _shots(tmp_path):
    d = os.environ.get("AXISLAB_SCREENSHOTS")
    p = pathlib.Path(d) if d else tmp_path
    p.mkdir(parents=True, exist_ok=True)
    return p


def test_no_console_errors_and_every_plot_drawn(page, tmp_path):
    name, d = page
    severe = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
    assert not severe, severe
    figures = d.execute_script("""
        return Array.from(document.querySelectorAll('[data-axislab-figure]')).map(e => {
          const svg = e.querySelector('svg.main-svg'), box = e.getBoundingClientRect();
          // A scatter trace is a group of the scatter layer; a heat map, an image in the heat-map layer.
          const drawn = e.querySelectorAll('.scatterlayer .trace').length + e.querySelectorAll('.heatmaplayer image').length;
          return [e.id, !!svg, box.width, box.height, drawn, (e.data || []).length];
        });""")
    assert figures
    for fid, svg, w, h, drawn, traces in figures:
        assert svg and w > 300 and h > 200, (fid, w, h)
        assert drawn == traces > 0, (fid, drawn, traces)
    d.execute_script("document.getElementById('axislab-fig-1').scrollIntoView()")
    d.save_screenshot(str(_shots(tmp_path) / f"report-{name}.png"))


def test_no_label_or_legend_prints_over_another(page):
    """In every figure no two static labels (a rank, a preset's name, a numbered error) overlap, and the
    legend does not overlap an axis title (a horizontal legend under a short plot once printed over its x
    axis's title)."""
    _, d = page
    found = d.execute_script("""
        const box = e => e.getBoundingClientRect();
        const cross = (a, b) => Math.max(0, Math.min(a.right, b.right) - Math.max(a.left, b.left))
                              * Math.max(0, Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top));
        const out = [];
        for (const f of document.querySelectorAll('[data-axislab-figure]')) {
          const labels = Array.from(f.querySelectorAll('.scatterlayer .textpoint text'))
            .filter(t => t.textContent.trim()).map(t => [t.textContent, box(t)]);
          for (let i = 0; i < labels.length; i++)
            for (let j = 0; j < i; j++)
              if (cross(labels[i][1], labels[j][1]) > 4) out.push([f.id, labels[i][0], labels[j][0]]);
          const legend = f.querySelector('.legend .bg');
          if (legend)
            for (const t of f.querySelectorAll('.g-xtitle text, .g-ytitle text, [class^="g-x"][class$="title"] text'))
              if (cross(box(legend), box(t)) > 4) out.push([f.id, 'legend', t.textContent]);
        }
        return out;""")
    assert not found, found


def test_dragging_on_the_path_zooms_it(page):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.support.ui import WebDriverWait

    _, d = page
    fig = d.find_element("id", "axislab-fig-1")
    d.execute_script("arguments[0].scrollIntoView()", fig)
    before = d.execute_script("return arguments[0]._fullLayout.xaxis.range.slice()", fig)
    drag = fig.find_element("css selector", ".nsewdrag")
    ActionChains(d).move_to_element_with_offset(drag, -100, -60).click_and_hold() \
        .move_by_offset(120, 80).release().perform()
    after = d.execute_script("return arguments[0]._fullLayout.xaxis.range.slice()", fig)
    assert after != before
    assert after[1] - after[0] < 0.5 * (before[1] - before[0])
    # Back to the whole path, for the next test (relayout is asynchronous: wait for its range).
    d.execute_script("Plotly.relayout(arguments[0], {'xaxis.autorange': true, 'yaxis.autorange': true})", fig)
    WebDriverWait(d, 5).until(lambda _: d.execute_script("return arguments[0]._fullLayout.xaxis.range.slice()", fig)
                              == before)


def test_a_legend_click_hides_its_run(page):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.support.ui import WebDriverWait

    _, d = page
    d.refresh()                          # a fresh page, whatever the tests before did to it
    fig = d.find_element("id", "axislab-fig-1")
    d.execute_script("arguments[0].scrollIntoView()", fig)
    # The second legend entry, and the traces it stands for (a legend group may be several traces).
    label = fig.find_elements("css selector", ".legend .traces .legendtext")[1].text
    visible = lambda: d.execute_script(  # noqa: E731
        "return arguments[0]._fullData.filter(t => t.name === arguments[1]).map(t => t.visible)", fig, label)
    assert visible() and all(v is True for v in visible()), label
    # plotly waits out its double-click delay (300 ms) before it acts on a single click.
    for want in ("legendonly", True):
        toggle = fig.find_elements("css selector", ".legend .traces .legendtoggle")[1]
        ActionChains(d).move_to_element(toggle).pause(0.2).click().perform()
        WebDriverWait(d, 5).until(lambda _: all(v == want for v in visible()))
