"""The HTML report opens in headless Chromium (the system's, driven by Selenium) with no
console errors and no network requests, shows the front, and a click on a point selects
that design into the detail view."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import polars as pl
import pytest

import rbla_sweep as rs

CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    r = rs.grid(20_000, space="thesis", out=out)  # a front at 20,000 designs
    page = out / "report.html"
    done = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "report", str(out), "-o", str(page)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return r, page


@pytest.mark.slow
def test_report_is_self_contained(report):
    _, page = report
    text = page.read_text()
    assert text.startswith("<!doctype html>") and text.count("<script>") == 2  # Plotly and the page, inline
    assert text.count("data:image/png;base64,") >= 1  # the best designs' pictures
    assert "Plotly.newPlot" in text
    # the summary says what was asked: the default model on the default car
    assert "<th>model</th><td>physical</td>" in text and "NISSAN ALTIMA SR/PLATINUM (FRB174)</td>" in text


def _driver():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1300,1000"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    return webdriver.Chrome(service=Service(DRIVER), options=opts)


def _no_error_and_nothing_fetched(driver):
    """No console errors, and nothing fetched but the page itself."""
    errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert not errors, errors
    requests = [json.loads(e["message"])["message"] for e in driver.get_log("performance")]
    urls = [m["params"]["request"]["url"] for m in requests if m["method"] == "Network.requestWillBeSent"]
    assert all(u.startswith(("file:", "data:")) for u in urls), urls


def _a_point_chosen(driver, page, front) -> int:
    """The report ``page`` opened, its front drawn (a marker per design of ``front``), and a
    click on a point: the design it selects into the detail view."""
    from selenium import webdriver
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get(page.as_uri())
    WebDriverWait(driver, 30).until(lambda d: d.execute_script("return document.body.dataset.ready === '1'"))
    points = driver.find_elements(By.CSS_SELECTOR, "#front .scatterlayer .point")
    assert len(points) == front.height
    webdriver.ActionChains(driver).move_to_element(points[0]).click().perform()
    WebDriverWait(driver, 10).until(lambda d: d.find_element(By.ID, "detail").get_attribute("data-design-id"))
    chosen = int(driver.find_element(By.ID, "detail").get_attribute("data-design-id"))
    assert chosen in set(front["design_id"].to_list())
    return chosen


@pytest.mark.skipif(not (CHROMIUM and DRIVER), reason="needs the system chromium and chromium-driver (.ci/run installs them)")
@pytest.mark.slow
def test_report_in_a_real_browser(report, tmp_path):
    from selenium.webdriver.common.by import By

    result, page = report
    driver = _driver()
    try:
        chosen = _a_point_chosen(driver, page, result.pareto)
        rows = driver.find_elements(By.CSS_SELECTOR, "#front-table tbody tr")
        assert len(rows) == result.pareto.height
        assert f"<td>{chosen}</td>" in driver.find_element(By.ID, "detail").get_attribute("innerHTML")
        # sorting: a click on a header orders the table by that column
        driver.find_element(By.CSS_SELECTOR, "#front-table th[data-col='rbla_mass_kg']").click()
        first = driver.find_element(By.CSS_SELECTOR, "#front-table tbody tr").get_attribute("data-id")
        assert int(first) == result.pareto.sort("rbla_mass_kg", "design_id")["design_id"][0]
        driver.save_screenshot(str(tmp_path / "report.png"))
        assert (tmp_path / "report.png").stat().st_size > 10_000
        _no_error_and_nothing_fetched(driver)
    finally:
        driver.quit()


@pytest.mark.skipif(not (CHROMIUM and DRIVER), reason="needs the system chromium and chromium-driver (.ci/run installs them)")
@pytest.mark.slow
def test_an_optimize_report_in_a_real_browser(tmp_path):
    """A search's report draws its refined front, a click selects a searched
    design, and its pictures (each best design's behaviour and trace, the convergence) are
    in the page, which fetches nothing."""
    from selenium.webdriver.common.by import By

    out = tmp_path / "o"
    result = rs.optimize(6000, out=out)
    page = tmp_path / "report.html"
    done = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "report", str(out), "-o", str(page)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    driver = _driver()
    try:
        _a_point_chosen(driver, page, result.pareto)
        captions = [c.text for c in driver.find_elements(By.CSS_SELECTOR, "figcaption")]
        assert "the search's convergence" in captions and len(captions) >= 2 * len(result.summary["best"]) + 1
        _no_error_and_nothing_fetched(driver)
    finally:
        driver.quit()


@pytest.mark.slow
def test_report_errors(tmp_path):
    r = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "report", str(tmp_path), "-o", str(tmp_path / "r.html")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "not a finished sweep or optimize output folder" in r.stderr
    assert not (tmp_path / "r.html").exists()


HOSTILE = "<img src=x onerror=document.body.dataset.xss=1>"


@pytest.mark.skipif(not (CHROMIUM and DRIVER), reason="needs the system chromium and chromium-driver (.ci/run installs them)")
@pytest.mark.slow
def test_hostile_names_stay_text(tmp_path):
    """A cycle file named like markup, its per-cycle column the first objective: the name
    shows as text in the table, the detail view and the metadata, and runs nothing."""
    from selenium import webdriver
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    cycle = tmp_path / f"{HOSTILE}.csv"
    from importlib import resources

    cycle.write_text(resources.files("rbla_sweep").joinpath("data/cycles/udds.csv").read_text())
    out = tmp_path / "run"
    rs.grid(3_000, cycle=["udds", str(cycle)], objectives=[(f"gain_{HOSTILE}", "max"), ("rbla_mass_kg", "min")],
            out=out, fatigue=False)
    page = tmp_path / "report.html"
    done = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "report", str(out), "-o", str(page)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    text = page.read_text()
    assert HOSTILE not in text.split('<script id="data"')[0]  # outside the JSON block only escaped
    driver = _driver()
    try:
        driver.get(page.as_uri())
        WebDriverWait(driver, 30).until(lambda d: d.execute_script("return document.body.dataset.ready === '1'"))
        rows = driver.find_elements(By.CSS_SELECTOR, "#front-table tbody tr")
        assert rows
        rows[0].click()
        points = driver.find_elements(By.CSS_SELECTOR, "#front .scatterlayer .point")
        webdriver.ActionChains(driver).move_to_element(points[0]).click().perform()
        headers = [th.text for th in driver.find_elements(By.CSS_SELECTOR, "#front-table th")]
        assert any(HOSTILE in h for h in headers)  # shown, as text
        assert driver.execute_script("return document.body.dataset.xss") is None
        assert not driver.find_elements(By.CSS_SELECTOR, "#front-table img, #detail img")
    finally:
        driver.quit()


@pytest.mark.slow
def test_the_report_of_a_small_run_holds_its_front(tmp_path):
    """The fast tier's report: a small run's page names the run and carries every front row."""
    from rbla_sweep.report.html import report_html

    out = tmp_path / "run"
    r = rs.grid(2000, out=out, keep="pareto", vehicle="thesis-sedan", model="thesis", fatigue=False)
    page = report_html(out)
    assert "<html" in page.lower() and "thesis-sedan" in page
    assert r.pareto.height >= 1 and all(f'"design_id": {i}' in page or f'"design_id":{i}' in page
                                        for i in r.pareto["design_id"])


@pytest.mark.skipif(not (CHROMIUM and DRIVER), reason="needs the system chromium and chromium-driver (.ci/run installs them)")
@pytest.mark.slow
def test_a_fleets_report_in_a_real_browser(tmp_path):
    """A fleet's page: its vehicles by weight and braking energy, a click on one draws its
    front; a vehicle named like markup shows as text; nothing fetched, no console errors."""
    from selenium import webdriver
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    out = tmp_path / "fleet"
    f = rs.fleet([{**rs.vehicle("midsize-sedan"), "name": HOSTILE}, "city-bus"], evals=6_000, out=out)
    page = tmp_path / "fleet.html"
    done = subprocess.run([sys.executable, "-m", "rbla_sweep.cli.parser", "report", str(out), "-o", str(page)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert HOSTILE not in page.read_text().split('<script id="data"')[0]
    driver = _driver()
    try:
        driver.get(page.as_uri())
        WebDriverWait(driver, 30).until(lambda d: d.execute_script("return document.body.dataset.ready === '1'"))
        points = driver.find_elements(By.CSS_SELECTOR, "#front .scatterlayer .point")
        assert len(points) == 2 * f.table.height  # each vehicle on both panels
        assert len(driver.find_elements(By.CSS_SELECTOR, "#front-table tbody tr")) == f.table.height
        webdriver.ActionChains(driver).move_to_element(points[0]).click().perform()
        WebDriverWait(driver, 10).until(lambda d: d.find_element(By.ID, "detail").get_attribute("data-design-id"))
        chosen = int(driver.find_element(By.ID, "detail").get_attribute("data-design-id"))
        WebDriverWait(driver, 10).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#extra .scatterlayer .point"))
        drawn = driver.find_elements(By.CSS_SELECTOR, "#extra .scatterlayer .point")
        assert len(drawn) == f.table.filter(pl.col("vehicle_index") == chosen)["front"][0]  # its front
        driver.find_element(By.CSS_SELECTOR, "#front-table th[data-col='test_weight_kg']").click()
        first = driver.find_element(By.CSS_SELECTOR, "#front-table tbody tr").get_attribute("data-id")
        assert int(first) == f.table.sort("test_weight_kg")["vehicle_index"][0]
        cells = [td.text for td in driver.find_elements(By.CSS_SELECTOR, "#front-table td")]
        assert HOSTILE in cells and driver.execute_script("return document.body.dataset.xss") is None
        assert not driver.find_elements(By.CSS_SELECTOR, "#front-table img, #detail img")
        _no_error_and_nothing_fetched(driver)
    finally:
        driver.quit()
