"""The wiring viewer in a real browser: Debian's headless Chromium driven by Selenium through
Debian's chromedriver (/usr/bin/chromedriver, so Selenium Manager never runs and downloads
nothing). Every name resolution fails in the browser: the page must work with no network."""

from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from cpgflow.runtime import Graph
from cpgflow.runtime.draw import draw

ROOT = Path(__file__).parents[2]
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


@pytest.fixture(scope="module")
def browser():
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",  # CI runs as root in a container
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--window-size=1400,900",
        "--host-resolver-rules=MAP * ~NOTFOUND",  # no network: a page that needs it logs errors
    ):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.implicitly_wait(0)
    yield driver
    driver.quit()


@pytest.fixture
def viewer(browser, tmp_path, monkeypatch):
    """The controller's viewer, its subgraphs closed (depth 1), loaded in the browser."""
    monkeypatch.chdir(ROOT)
    page = draw(Graph.load("graphs/amos_wd06.yaml"), tmp_path / "wiring.html", depth=1)
    browser.get(page.as_uri())
    browser.get_log("browser")  # what an earlier page logged
    yield browser
    browser.save_screenshot(str(tmp_path / "viewer.png"))
    assert (tmp_path / "viewer.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def drawn(browser, selector: str) -> list:
    return browser.find_elements(By.CSS_SELECTOR, selector)


def errors(browser) -> list[dict]:
    return [entry for entry in browser.get_log("browser") if entry["level"] in ("SEVERE", "WARNING")]


def test_the_page_loads_with_no_console_errors_and_draws_the_closed_subgraphs(browser, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    page = draw(Graph.load("graphs/amos_wd06.yaml"), tmp_path / "wiring.html", depth=1)
    browser.get(page.as_uri())
    assert errors(browser) == []
    assert browser.find_element(By.TAG_NAME, "body").get_attribute("data-rendered") == "1"
    subgraphs = {g.get_attribute("data-subgraph") for g in drawn(browser, "[data-subgraph]")}
    assert subgraphs == {"pre", "gait", "cpg", "post", "orient", "motor", "reflex"}
    # the one plain block at the top: the commands of the previous tick, fed back to pre
    blocks = [b.get_attribute("data-block") for b in drawn(browser, "[data-block]")]
    assert blocks == ["m_last"] and len(drawn(browser, "[data-terminal]")) == 21
    assert drawn(browser, "#legend svg [data-legend]")
    browser.save_screenshot(str(tmp_path / "loaded.png"))


def test_a_subgraph_opens_and_closes(viewer):
    viewer.find_element(By.CSS_SELECTOR, '[data-subgraph="pre"] [data-toggle="pre"]').click()
    assert drawn(viewer, '[data-cluster="pre"]') and not drawn(viewer, '[data-subgraph="pre"]')
    blocks = len(Graph.load(ROOT / "graphs/preprocessing.yaml").nodes)  # preprocessing's blocks
    assert len(drawn(viewer, "[data-block]")) == blocks + 1  # ... and m_last
    # a wire from inside the opened subgraph to a closed one starts at the block's own port
    assert drawn(viewer, '[data-from="pre.upside_down.y"][data-to="gait.upside_down"]')
    viewer.find_element(By.CSS_SELECTOR, '[data-cluster="pre"] [data-toggle="pre"]').click()
    assert drawn(viewer, '[data-subgraph="pre"]') and len(drawn(viewer, "[data-block]")) == 1
    assert errors(viewer) == []


def test_search_finds_a_block_inside_a_closed_subgraph_and_opens_it(viewer):
    search = viewer.find_element(By.ID, "search")
    search.send_keys("up_sl")
    assert [li.text for li in drawn(viewer, "#matches li")] == ["pre.up_slope"]
    search.send_keys(Keys.ENTER)
    assert drawn(viewer, '[data-cluster="pre"]')
    (block,) = drawn(viewer, '[data-block="pre.up_slope"]')
    assert "selected" in block.get_attribute("class")
    assert viewer.find_element(By.CSS_SELECTOR, "#details h2").text == "pre.up_slope"
    # it is brought into view
    box, canvas = block.rect, viewer.find_element(By.ID, "canvas").rect
    assert canvas["x"] <= box["x"] and box["x"] + box["width"] <= canvas["x"] + canvas["width"]
    assert canvas["y"] <= box["y"] and box["y"] + box["height"] <= canvas["y"] + canvas["height"]
    assert errors(viewer) == []


def _line(start: str) -> int:
    """The line of graphs/preprocessing.yaml that is ``start`` (its block's entry)."""
    lines = (ROOT / "graphs" / "preprocessing.yaml").read_text().splitlines()
    return next(i for i, line in enumerate(lines, 1) if line == start)


def test_a_click_on_a_block_shows_its_type_ports_parameters_comments_and_docs(viewer):
    viewer.find_element(By.CSS_SELECTOR, '[data-toggle="pre"]').click()
    viewer.find_element(By.CSS_SELECTOR, '[data-block="pre.up_slope"]').click()
    details = viewer.find_element(By.ID, "details")
    assert (
        details.find_element(By.CSS_SELECTOR, ".type").text
        == "ThresholdDetector (cpgflow.blocks.preprocessing)"
    )
    assert f"graphs/preprocessing.yaml:{_line('  up_slope:')}:3" in details.text
    tables = details.find_elements(By.TAG_NAME, "table")
    inputs, outputs, params = (
        [
            [td.text for td in tr.find_elements(By.TAG_NAME, "td")]
            for tr in t.find_elements(By.TAG_NAME, "tr")[1:]
        ]
        for t in tables
    )
    assert inputs[0][:4] == ["x", "float64", "", "pre.incline.y"]
    assert outputs[0][:4] == ["y", "float64", "", "state y"]
    threshold = next(row for row in params if row[0] == "threshold")
    assert threshold == [
        "threshold",
        "0.12",
        f"graphs/preprocessing.yaml:{_line('  up_slope:') + 3}:7",
        "[D] 0.12 rad = 6.9° nose up",
    ]
    assert "Schmitt trigger" in details.find_element(By.CSS_SELECTOR, "pre.doc").text
    # a subgraph's details, and its button that opens it
    viewer.find_element(By.ID, "search").send_keys("cpg")
    viewer.find_element(By.CSS_SELECTOR, '#matches li[data-match="cpg"]').click()
    assert details.find_element(By.TAG_NAME, "h2").text == "cpg"
    assert "file graphs/cpg.yaml" in details.text and "subgraph cpg" in details.text
    details.find_element(By.TAG_NAME, "button").click()
    assert drawn(viewer, '[data-block="cpg.cpg"]') and drawn(viewer, '[data-cluster="cpg"]')
    viewer.find_element(By.ID, "search").send_keys(".cpg", Keys.ENTER)
    assert details.find_element(By.TAG_NAME, "h2").text == "cpg.cpg"
    assert (
        "[P]; x0 = (0, 0), the initial state [G]" in details.find_element(By.CSS_SELECTOR, "pre.comment").text
    )
    assert errors(viewer) == []


def test_hovering_a_wire_shows_its_source_and_destination_ports(viewer):
    tip = viewer.find_element(By.ID, "tip")
    assert not tip.is_displayed()
    hit = viewer.find_element(By.CSS_SELECTOR, '[data-from="gait.p"][data-to="cpg.p"] path.hit')
    ActionChains(viewer).move_to_element(hit).perform()
    assert tip.is_displayed() and tip.text == "gait.p → cpg.p (value of the previous tick)"
    ActionChains(viewer).move_to_element(viewer.find_element(By.ID, "search")).perform()
    assert not tip.is_displayed()
