"""report.html in a real browser: headless Chromium (Debian's `chromium`,
installed by run-tests.sh where missing) loads each kind of report from a
file:// URL with the network off (a network namespace of its own where the
machine allows one, and every host unresolvable, every proxy closed), and the
tests read what it rendered:

- every figure became a plotly chart (its SVG traces drawn), with the trace
  names of its figure in its legend and the values of the CSV the same run
  wrote, to the bit;
- the tables are there with the CSV's rows;
- the console stayed empty (no error, no warning);
- a screenshot is not blank.

The page itself may request nothing: no element has a src or href outside
the page, and its Content-Security-Policy forbids every fetch."""

from __future__ import annotations

import hashlib
import html
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from test_cli import read_csv

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
OFFLINE = ["--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9", "--no-proxy-server=false"]


@pytest.fixture(scope="module")
def chromium() -> list:
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed: run-tests.sh installs Debian's chromium")
        pytest.skip("chromium is not installed (run-tests.sh installs it)")
    isolated = subprocess.run(["unshare", "-rn", "true"], capture_output=True).returncode == 0 if shutil.which("unshare") else False
    prefix = ["unshare", "-rn"] if isolated else []
    return prefix + [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                     "--disable-extensions", "--disable-background-networking", *OFFLINE]


def browse(chromium, page: Path, *action) -> subprocess.CompletedProcess:
    return subprocess.run([*chromium, "--enable-logging=stderr", "--v=0", "--virtual-time-budget=20000",
                           *action, page.resolve().as_uri()], capture_output=True, text=True, timeout=180)


def console(stderr: str) -> list:
    """The console messages of the page: Chromium's own pages (a source
    under chrome://, such as its omnibox popup's "Slow network is detected"
    with the network cut off) are not the report's."""
    return [
        line
        for line in stderr.splitlines()
        if ":CONSOLE" in line and not re.search(r'source: chrome://\S*', line)
    ]


def figures(page_text: str) -> list:
    """(div id, figure JSON) of every figure the page holds."""
    found = re.findall(r'<script type="application/json" class="figure" data-target="([^"]+)">(.*?)</script>',
                       page_text, flags=re.S)
    return [(target, json.loads(text)) for target, text in found]


def rendered(dom: str, target: str) -> str:
    """The rendered chart of div `target` in the DOM Chromium dumped."""
    start = dom.index(f'id="{target}"')
    end = dom.index(f'data-target="{target}"', start)
    return dom[start:end]


def no_outside_references(markup: str):
    """No element (outside scripts: plotly.js holds URLs as strings) has a
    src or href but a fragment or a data: URL."""
    elements = re.sub(r"<script\b.*?</script>", "", markup, flags=re.S)
    for attr in re.findall(r'\s(?:src|href)\s*=\s*"([^"]*)"', elements):
        assert attr.startswith(("#", "data:")), attr


def check_page(chromium, page: Path, plots: bool = True) -> tuple:
    text = page.read_text(encoding="utf-8")
    no_outside_references(text)
    assert "default-src 'none'" in text
    r = browse(chromium, page, "--dump-dom")
    assert r.returncode == 0, r.stderr[-2000:]
    assert console(r.stderr) == [], console(r.stderr)
    dom = r.stdout
    no_outside_references(dom)
    figs = figures(text)
    assert bool(figs) == plots, len(figs)
    assert dom.count('class="plot js-plotly-plot"') == len(figs)
    for target, fig in figs:
        chart = rendered(dom, target)
        names = [t["name"] for t in fig["data"]]
        kind = fig["data"][0]["type"]  # scatter, or bar (a tornado)
        assert chart.count(f'class="trace {kind}') == len(names), (target, kind)
        if len(names) > 1:
            legend = [html.unescape(t) for t in re.findall(r'class="legendtext"[^>]*>([^<]*)<', chart)]
            assert legend == names, (target, legend, names)
        assert fig["layout"]["xaxis"]["title"]["text"] and fig["layout"]["yaxis"]["title"]["text"]
        assert "(" in fig["layout"]["yaxis"]["title"]["text"], "no unit on the y axis"
    return text, dom, figs


def table_rows(dom: str, caption_start: str) -> list:
    i = dom.index(f"<caption>{html.escape(caption_start, quote=False)}")
    table = dom[dom.index("<tbody>", i):dom.index("</table>", i)]
    return [[html.unescape(c) for c in re.findall(r"<td>(.*?)</td>", row)] for row in re.findall(r"<tr>(.*?)</tr>", table)]


@pytest.fixture(scope="module")
def run_report(shake_cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "run"
    subprocess.run([str(shake_cli), "run", "example:sedan-hem", "--out", str(out), "-q"], check=True)
    return out


def test_run_report_renders_its_plots_and_tables_offline(chromium, run_report, shake_cli):
    text, dom, figs = check_page(chromium, run_report / "report.html")
    # the seat-track chart: one trace per road input, frf.csv's magnitudes to the bit
    frf = read_csv(run_report / "frf.csv")
    seat = next(fig for _, fig in figs if "seat track `driver`" in fig["layout"]["title"]["text"])
    assert [t["name"] for t in seat["data"]] == ["LF", "RF", "LR", "RR"]
    for trace in seat["data"]:
        rows = frf[(frf["response"] == "accel:seat.driver") & (frf["input"] == trace["name"])]
        np.testing.assert_array_equal(trace["x"], rows["frequency_hz"])
        np.testing.assert_array_equal(trace["y"], rows["magnitude"])
    assert seat["layout"]["yaxis"]["title"]["text"] == "|acceleration| ((m/s^2)/m)"
    # the peaks table holds peaks.csv's rows
    peaks = read_csv(run_report / "peaks.csv")
    rows = table_rows(dom, "Peaks in 4:25 Hz")
    assert len(rows) == len(peaks)
    lf = next(r for r in rows if r[:2] == ["accel:seat.driver", "LF"])
    csv_lf = peaks[(peaks["response"] == "accel:seat.driver") & (peaks["input"] == "LF")].iloc[0]
    assert float(lf[2].rstrip(" *")) == pytest.approx(csv_lf["frequency_hz"], abs=5e-4)
    assert float(lf[3]) == pytest.approx(csv_lf["magnitude"], rel=1e-4)
    # the model as understood, and its hash: the SHA-256 of `convert`'s SI form
    mounts = table_rows(dom, "Mounts as understood")
    assert [r[0] for r in mounts] == ["right", "left", "front", "rear"]
    assert mounts[0][1] == "hydraulic (lumped)"
    converted = subprocess.run([str(shake_cli), "convert", "example:sedan-hem", "-"], check=True,
                               capture_output=True, text=True).stdout
    si = "".join(line for line in converted.splitlines(keepends=True) if not line.startswith("#"))
    assert hashlib.sha256(si.encode()).hexdigest() in dom
    assert "shake-cli run example:sedan-hem" in dom


def test_idle_and_compare_reports_render(chromium, shake_cli, tmp_path):
    idle = tmp_path / "idle.html"
    subprocess.run([str(shake_cli), "idle", "example:sedan-hem", "--report", str(idle), "-q"], check=True)
    _, dom, figs = check_page(chromium, idle)
    seat = figs[0][1]
    assert seat["layout"]["xaxis"]["title"]["text"] == "Engine speed (rpm)"
    rows = table_rows(dom, "At the idle speed 750 rpm")
    assert rows[0][0] == "accel:seat.driver" and rows[0][-1] == "m/s^2"

    out = tmp_path / "cmp"
    subprocess.run([str(shake_cli), "compare", "example:sedan-rubber", "example:sedan-hem", "example:sedan-hem-hysteretic",
                    "--out", str(out), "-q"], check=True)
    _, dom, figs = check_page(chromium, out / "report.html")
    overlay = next(fig for _, fig in figs if "seat track `driver`" in fig["layout"]["title"]["text"])
    assert [t["name"] for t in overlay["data"]] == ["A: sedan-rubber", "B: sedan-hem", "C: sedan-hem-hysteretic"]
    assert [t["line"].get("dash") for t in overlay["data"]] == [None, "dash", "dash"]
    rows = table_rows(dom, "Seat-track and body-acceleration peaks")
    assert {r[2] for r in rows} == {"sedan-hem", "sedan-hem-hysteretic"}
    assert table_rows(dom, "Mounts as understood")  # every model's mounts


def test_a_hostile_name_stays_text(chromium, shake_cli, tmp_path):
    name = '</script><img src=x onerror="console.error(1)">&amp;'
    text = subprocess.run([str(shake_cli), "example", "sedan-hem"], check=True, capture_output=True, text=True).stdout
    model = tmp_path / "car.yaml"
    model.write_text(text.replace("name: sedan-hem", f"name: {json.dumps(name)}", 1))
    out = tmp_path / "o"
    subprocess.run([str(shake_cli), "run", str(model), "--out", str(out), "-q", "--freq", "1:20:0.5"], check=True)
    page, dom, figs = check_page(chromium, out / "report.html")
    assert "<img" not in dom.split("<body", 1)[1].replace("&lt;img", "")  # never an element
    assert any(name in fig["layout"]["title"]["text"] for _, fig in figs)


def test_a_screenshot_is_not_blank(chromium, run_report, tmp_path):
    from PIL import Image  # matplotlib's dependency, in the test environment

    shot = tmp_path / "report.png"
    r = browse(chromium, run_report / "report.html", "--hide-scrollbars", "--window-size=1280,1600",
               f"--screenshot={shot}")
    assert r.returncode == 0 and shot.is_file(), r.stderr[-2000:]
    image = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert image.shape[:2] == (1600, 1280)
    ink = (image.sum(axis=2) < 600).mean()  # darker than light grey
    assert ink > 0.01, ink
    # colour: the plot lines are drawn (the SVG palette's blue, 0 114 178)
    blue = (abs(image[..., 0] - 0) < 40) & (abs(image[..., 1] - 114) < 40) & (abs(image[..., 2] - 178) < 40)
    assert blue.sum() > 200, blue.sum()


def test_modes_and_ride_reports_render(chromium, shake_cli, tmp_path):
    subprocess.run([str(shake_cli), "modes", "example:sedan-hem", "--out", str(tmp_path / "m"), "-q"], check=True)
    _, dom, _ = check_page(chromium, tmp_path / "m" / "report.html", plots=False)
    modes = read_csv(tmp_path / "m" / "modes.csv")
    rows = table_rows(dom, f"{len(modes)} modes")
    assert [r[1] for r in rows] == list(modes["name"])
    assert [float(r[2]) for r in rows] == pytest.approx(list(modes["frequency_hz"]), abs=5e-4)
    assert table_rows(dom, "Kinetic energy per DOF (%), powertrain")

    subprocess.run([str(shake_cli), "ride", "example:sedan-hem", "--road", "C", "--speed-kmh", "30:90:30",
                    "--out", str(tmp_path / "r"), "-q"], check=True)
    _, dom, figs = check_page(chromium, tmp_path / "r" / "report.html")
    ride = read_csv(tmp_path / "r" / "ride.csv")
    trace = figs[0][1]["data"][0]
    np.testing.assert_array_equal(trace["x"], ride["speed_kmh"])
    np.testing.assert_array_equal(trace["y"], ride["weighted_rms"])
    assert figs[0][1]["layout"]["xaxis"]["title"]["text"] == "Speed (km/h)"
    assert len(table_rows(dom, "Seat-track vertical acceleration")) == len(ride)


STUDY_DATA = Path(__file__).resolve().parents[2] / "shake-cli" / "tests" / "data" / "study"


def test_study_report_renders(chromium, shake_cli, tmp_path):
    out = tmp_path / "s"
    subprocess.run([str(shake_cli), "study", "example:sedan-hem", str(STUDY_DATA / "doe.yaml"), "--out", str(out), "-q"],
                   check=True)
    _, dom, figs = check_page(chromium, out / "report.html")
    designs = read_csv(out / "designs.csv")
    rows = table_rows(dom, "Every design (designs.csv)")
    assert len(rows) == len(designs)
    assert 'class="data sortable"' in dom
    metrics = [c for c in designs.columns if c not in ("design", "error") and not c.startswith("mounts.")]
    pareto = [fig for _, fig in figs if fig["data"][-1]["name"] == "Pareto front"]
    assert len(pareto) == 1
    points = pareto[0]["data"][0]
    np.testing.assert_array_equal(points["x"], designs[metrics[0]])
    np.testing.assert_array_equal(points["y"], designs[metrics[1]])
    # every point of the front is dominated by no design
    fx, fy = pareto[0]["data"][1]["x"], pareto[0]["data"][1]["y"]
    for x, y in zip(fx, fy):
        assert not ((designs[metrics[0]] <= x) & (designs[metrics[1]] <= y)
                    & ((designs[metrics[0]] < x) | (designs[metrics[1]] < y))).any()
    tornado = [fig for _, fig in figs if fig["data"][0]["type"] == "bar"]
    assert len(tornado) == 1 and len(tornado[0]["data"]) == 2


def test_ride_time_history_report_renders(chromium, shake_cli, tmp_path):
    out = tmp_path / "t"
    subprocess.run([str(shake_cli), "ride", "example:sedan-hem", "--road", "C", "--speed-kmh", "60",
                    "--time-domain", "--duration-s", "4", "--seed", "2", "--out", str(out), "-q"], check=True)
    _, dom, figs = check_page(chromium, out / "report.html")
    history = read_csv(out / "ride_time.csv")
    fig = figs[0][1]
    assert fig["layout"]["xaxis"]["title"]["text"] == "Time (s)"
    unweighted, weighted = fig["data"][0], fig["data"][1]
    seat = history[history["response"] == "accel:seat.driver"]
    np.testing.assert_array_equal(unweighted["x"], seat["time_s"])
    np.testing.assert_array_equal(unweighted["y"], seat["value"])
    np.testing.assert_array_equal(weighted["y"], seat["weighted"])
    rows = table_rows(dom, "Seat-track vertical acceleration, time domain")
    assert [r[0] for r in rows] == ["accel:seat.driver"]


def test_static_report_draws_the_static_curves(chromium, shake_cli, tmp_path):
    out = tmp_path / "s"
    subprocess.run([str(shake_cli), "static", "example:sedan-hem-i4", "--load-case", "drive_1st", "--out", str(out),
                    "-q"], check=True)
    _, dom, figs = check_page(chromium, out / "report.html")
    static = read_csv(out / "static.csv")
    curves = [fig for _, fig in figs if "static curves of mount" in fig["layout"]["title"]["text"]]
    assert curves, [fig["layout"]["title"]["text"] for _, fig in figs]
    for fig in curves:
        assert fig["layout"]["xaxis"]["title"]["text"] == "Deflection (mm)"
        mount_axis = fig["layout"]["title"]["text"].rsplit(": ", 1)[1]  # e.g. left.w
        mount, axis = mount_axis.rsplit(".", 1)
        names = [t["name"] for t in fig["data"]]
        assert names[:2] == ["static curve", "data"]
        # each load case's operating point is static.csv's deflection and load
        for case in set(static["case"]):
            point = next(t for t in fig["data"] if t["name"] == case)
            row = static[(static["case"] == case) & (static["mount"] == mount) & (static["axis"] == axis)]
            assert point["x"][0] == pytest.approx(row["deflection_m"].item() * 1e3, rel=1e-12)
            assert point["y"][0] == row["load_n"].item()
