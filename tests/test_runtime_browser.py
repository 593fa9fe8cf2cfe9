"""The operator web page in a real browser: headless Debian chromium driven by selenium.

Each test starts ``physio serve PLAN ... --port N`` as a subprocess, reads its first stdout
line (``{"type": "listening", "url": ...}``), opens the page at that URL and drives it as an
operator would: counted reps typed and sent, the patient's answer typed when the question
appears, an override outside the limits, a bad entry. Every wait is bounded; the server is
terminated (then killed) at the end of each test. Skipped, with the reason, where chromium,
chromedriver or selenium are not installed (``.ci/run`` installs them on Debian).

``PHYSIO_SCREENSHOT=path.png`` saves a screenshot of a live session's page near its end (how
``docs/operator_page.png`` is made); ``PHYSIO_SCALE_SCREENSHOT`` the tap-scale offered after
unreadable answers (``docs/operator_scale.png``), ``PHYSIO_REST_SCREENSHOT`` a rest being
counted down (``docs/operator_rest.png``).
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from queue import Empty, Queue

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
PLAN = ROOT / "plans" / "paper_complex.yaml"
PATIENT = ROOT / "patients" / "average_performer.yaml"
PATTERN = ROOT / "patients" / "patterns" / "linear.yaml"
N_SETS = 18
WAIT = 20  # seconds for any one thing to appear on the page
SERVER_START = 90  # seconds for the server to print its listening line (first compile)
FIRST = 60  # seconds for the first instruction or a whole simulated session (may compile)

CHROMIUM = next(
    (p for p in (shutil.which("chromium"), "/usr/bin/chromium") if p and Path(p).exists()),
    None,
)
CHROMEDRIVER = next(
    (p for p in ("/usr/bin/chromedriver", shutil.which("chromedriver")) if p and Path(p).exists()),
    None,
)

if importlib.util.find_spec("selenium") is None:
    pytest.skip("selenium is not installed (pip install selenium)", allow_module_level=True)
if CHROMIUM is None or CHROMEDRIVER is None:
    pytest.skip(
        "no headless browser: Debian's chromium and chromium-driver are not installed "
        "(apt-get install chromium chromium-driver; .ci/run does this as root)",
        allow_module_level=True,
    )
if importlib.util.find_spec("physio_dsl.runtime.server") is None:
    pytest.skip("physio serve (physio_dsl.runtime.server) is not built", allow_module_level=True)

from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402
from selenium.webdriver.remote.webdriver import WebDriver  # noqa: E402
from selenium.webdriver.remote.webelement import WebElement  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

# -- the server ---------------------------------------------------------------------------


def plan_with_safety(folder: Path, **limits: object) -> Path:
    """The shipped plan with these ``safety`` limits set (written next to links to the
    shipped patients and policies it names relatively)."""
    data = yaml.safe_load(PLAN.read_text())
    data["safety"] = {**(data.get("safety") or {}), **limits}
    for name in ("patients", "policies", "schemas"):
        (folder / name).symlink_to(ROOT / name, target_is_directory=True)
    (folder / "plans").mkdir()
    plan = folder / "plans" / PLAN.name
    plan.write_text(yaml.safe_dump(data, sort_keys=False))
    return plan


@contextmanager
def serve(
    log_dir: Path,
    *extra: str,
    plan: Path = PLAN,
    running: list[subprocess.Popen] | None = None,
    listening: dict | None = None,
) -> Iterator[str]:
    """Run ``physio serve --port 0`` (any free port); yield the operator page's URL it
    prints (the whole ``listening`` line goes into ``listening``); stop it after."""
    who = ["--profile", str(PATIENT)]
    who += ["--pattern", str(PATTERN)] if "--simulate" in extra else ["--patient-id", "P017"]
    cmd = [
        sys.executable,
        "-m",
        "physio_dsl",
        "serve",
        str(plan),
        *who,
        "--policy",
        "heuristic",
        "--log",
        str(log_dir),
        "--port",
        "0",
        *extra,
    ]
    stderr_path = log_dir.parent / f"{log_dir.name}.stderr.txt"
    with stderr_path.open("w") as stderr:
        proc = subprocess.Popen(
            cmd,
            cwd=ROOT,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=stderr,
            text=True,
        )
        lines: Queue[str] = Queue()

        def drain() -> None:  # read stdout to the end so the server never blocks on it
            assert proc.stdout is not None
            for line in proc.stdout:
                lines.put(line)

        threading.Thread(target=drain, daemon=True).start()
        try:
            try:
                first = lines.get(timeout=SERVER_START)
            except Empty:
                pytest.fail(f"physio serve printed nothing in {SERVER_START} s: {cmd}")
            line = json.loads(first)
            assert line["type"] == "listening", first
            assert line["url"].startswith("http://127.0.0.1:"), first
            assert line["url"].endswith(f"/#token={line['tokens']['operator']}"), first
            if running is not None:
                running.append(proc)
            if listening is not None:
                listening.update(line)
            yield line["url"]
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=10)
    # Shown by pytest when the test fails: what the server said on stderr.
    print(f"physio serve exited {proc.returncode}; stderr:", file=sys.stderr)
    print(stderr_path.read_text()[-4000:], file=sys.stderr)


# -- the browser --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[WebDriver]:
    options = Options()
    assert CHROMIUM is not None and CHROMEDRIVER is not None
    options.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",  # CI runs as root
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--window-size=1280,1100",
        f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}",
    ):
        options.add_argument(arg)
    # The driver path is given, and selenium-manager is told not to download anything.
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("SE_OFFLINE", "true")
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(WAIT)
    try:
        yield driver
    finally:
        driver.quit()


def by_id(driver: WebDriver, id_: str) -> WebElement:
    return driver.find_element(By.ID, id_)


def text(driver: WebDriver, id_: str) -> str:
    return str(by_id(driver, id_).text).strip()


def wait(
    driver: WebDriver, what: str, condition: Callable[[WebDriver], object], timeout: float = WAIT
) -> object:
    return WebDriverWait(driver, timeout, poll_frequency=0.05).until(
        lambda d: condition(d), message=f"waiting for {what}"
    )


def enter(driver: WebDriver, field: str, value: str, press_enter: bool = False) -> None:
    """Type ``value`` in the field, then press Enter or click its form's Send button."""
    box = by_id(driver, field)
    box.clear()
    if press_enter:
        box.send_keys(value + Keys.ENTER)
        return
    box.send_keys(value)
    box.find_element(By.XPATH, "./ancestor::form").find_element(
        By.CSS_SELECTOR, "button[type=submit]"
    ).click()


# Where the page is, in one round trip: the set shown, the question (set, attempt) if one is
# shown, whether the summary is shown, and how many errors have been shown.
WHERE = """
const q = document.getElementById("question");
return [
  Number(document.getElementById("instruction").dataset.set || 0),
  q.hidden ? null : [Number(q.dataset.set || 0), Number(q.dataset.attempt || 0)],
  !document.getElementById("summary").hidden,
  Number(document.getElementById("errors").dataset.count || 0),
];
"""


def where(driver: WebDriver) -> tuple[int, tuple[int, int] | None, bool, int]:
    k, q, done, errors = driver.execute_script(WHERE)
    return int(k), (None if q is None else (int(q[0]), int(q[1]))), bool(done), int(errors)


def shown_set(driver: WebDriver) -> int:
    value = by_id(driver, "instruction").get_attribute("data-set") or "0"
    return int(value)


def question_key(driver: WebDriver) -> tuple[int, int] | None:
    q = by_id(driver, "question")
    if not q.is_displayed():
        return None
    return int(q.get_attribute("data-set") or 0), int(q.get_attribute("data-attempt") or 0)


def error_count(driver: WebDriver) -> int:
    return int(by_id(driver, "errors").get_attribute("data-count") or 0)


def ended(driver: WebDriver) -> bool:
    return bool(by_id(driver, "summary").is_displayed())


def open_page(driver: WebDriver, url: str) -> None:
    driver.get(url)
    wait(driver, "the first instruction", lambda d: shown_set(d) >= 1, timeout=FIRST)
    assert not by_id(driver, "errors").is_displayed(), text(driver, "errors")


def screenshot(driver: WebDriver, path: Path) -> None:
    """The whole page (not only the window) as a PNG."""
    height = int(driver.execute_script("return document.documentElement.scrollHeight"))
    metrics = {"width": 1280, "height": height, "deviceScaleFactor": 1, "mobile": False}
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", metrics)
    driver.save_screenshot(str(path))
    driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})


def log_records(log_dir: Path, shown: str) -> list[dict]:
    path = Path(shown)
    if not path.is_absolute():
        path = ROOT / path
    if not path.is_file():
        files = sorted(log_dir.rglob("*.jsonl"))
        assert files, f"no session log in {log_dir}"
        path = files[0]
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


# Every input has a <label>, every button a text or aria-label.
UNNAMED_CONTROLS = """
return Array.from(document.querySelectorAll("input, button, select, textarea"))
  .filter((el) => !(el.labels && el.labels.length) && !el.getAttribute("aria-label")
    && !(el.tagName === "BUTTON" && el.textContent.trim()))
  .map((el) => el.id || el.outerHTML);
"""


# -- the tests ----------------------------------------------------------------------------


def test_browser_session_completes_all_sets(browser: WebDriver, tmp_path: Path) -> None:
    """An operator completes the 18 sets on the page: reps typed, each question answered."""
    log_dir = tmp_path / "log"
    answers = iter(["It was quite hard", "fine thanks", "moderate, a bit tiring"])
    with serve(log_dir) as url:
        open_page(browser, url)
        assert text(browser, "n-sets") == str(N_SETS)
        done_sets: set[int] = set()
        typed: dict[int, int] = {}
        answered: set[tuple[int, int]] = set()
        off_topic_asked_again = False
        for _ in range(10 * N_SETS):  # bounded: each turn waits for the page to move on
            k, q, done, _errors = where(browser)
            if done:
                break
            if q is not None and q not in answered:
                answered.add(q)
                set_no, attempt = q
                if set_no == N_SETS - 3 and (shot := os.environ.get("PHYSIO_SCREENSHOT")):
                    screenshot(browser, Path(shot))
                assert text(browser, "question-text")
                if set_no == 3 and attempt == 1:
                    enter(browser, "answer-text", "what is for lunch?")  # off-topic: asked again
                elif set_no == 3:
                    off_topic_asked_again = True
                    enter(browser, "pe-input", "4")
                elif attempt == 1 and (a := next(answers, None)) is not None:
                    enter(browser, "answer-text", a)
                else:
                    enter(browser, "pe-input", "3.5")
            elif k not in done_sets and q is None:
                done_sets.add(k)
                instructed = int(text(browser, "instructed-reps"))
                assert text(browser, "utterance") not in ("", "–")
                assert text(browser, "caption") not in ("", "–")
                assert text(browser, "robot-action").startswith("instruct-")
                typed[k] = max(instructed - (k % 4 == 2), 0)  # now and then one short
                enter(browser, "reps-input", str(typed[k]), press_enter=k % 2 == 0)
            wait(
                browser,
                f"the page to move on from set {k}",
                lambda d, k=k, q=q: (
                    (now := where(d))[2] or now[0] != k or now[1] not in (None, q) or now[3] > 0
                ),
            )
            assert error_count(browser) == 0, text(browser, "errors")
        assert ended(browser), "the session did not end on the page"
        assert off_topic_asked_again, "an off-topic answer was not asked again"
        assert text(browser, "summary-sets") == str(N_SETS)
        assert by_id(browser, "chart").get_attribute("data-sets") == str(N_SETS)
        rows = browser.find_elements(By.CSS_SELECTOR, "#history-table tbody tr")
        assert len(rows) == N_SETS
        assert len(browser.find_elements(By.CSS_SELECTOR, "#history-svg g.set")) == N_SETS
        records = log_records(log_dir, text(browser, "summary-log"))
        assert len(records) == N_SETS
        assert [r["set"] for r in records] == list(range(1, N_SETS + 1))
        # What the operator typed is what the log says was counted and heard, and nothing
        # the patient model made up is in it or on the page.
        assert {r["set"]: r["observed_reps"] for r in records if r["set"] in typed} == typed
        assert records[2]["reported_pe"] == pytest.approx(4.0)  # typed after off-topic
        assert all(r["counted_by"] == "operator" for r in records)
        assert not any({"baseline_reps", "pe_score", "reward"} & set(r) for r in records)
        assert not by_id(browser, "summary-reward-row").is_displayed()
        assert "model" not in text(browser, "feedback")


def test_override_outside_limits_needs_confirmation(browser: WebDriver, tmp_path: Path) -> None:
    """With max_reps 5 below the plan's goal of 7, the page shows the shield's change (the
    policy asked 7, the rule); an override above max_reps is refused with an error until the
    confirm box is ticked; a PE of 8 (stop_if_pe_at_least 6) shows the rest; stop asks
    first, then ends the session."""
    plan = plan_with_safety(tmp_path, max_reps=5, stop_if_pe_at_least=6, rest_seconds=30)
    with serve(tmp_path / "log", plan=plan) as url:
        open_page(browser, url)
        limits = text(browser, "limits")  # "1–5 reps"
        high = int(limits.split("–")[1].split()[0])
        assert high == 5, limits
        assert text(browser, "instructed-reps") == "5"
        assert by_id(browser, "shield-note").is_displayed()
        assert int(text(browser, "requested-reps")) > 5
        assert text(browser, "shield-rule") == "max_reps"
        assert text(browser, "shield-note").endswith("changed it to 5.")
        unnamed = browser.execute_script(UNNAMED_CONTROLS)
        assert unnamed == [], f"controls without an accessible label: {unnamed}"
        before = error_count(browser)
        enter(browser, "override-reps", str(high + 3))
        wait(browser, "the refusal", lambda d: error_count(d) > before)
        assert by_id(browser, "errors").get_attribute("role") == "alert"
        assert text(browser, "error-text")
        assert text(browser, "instructed-reps") != str(high + 3)

        by_id(browser, "override-confirm").click()
        enter(browser, "override-reps", str(high + 3))
        wait(
            browser,
            "the overridden instruction",
            lambda d: text(d, "instructed-reps") == str(high + 3),
        )
        assert "override" in text(browser, "source")
        assert text(browser, "shield-rule") == "confirmed_override"
        assert text(browser, "shield-note").startswith("The operator asked for")
        assert not by_id(browser, "override-confirm").is_selected()  # one override, one confirm
        assert not by_id(browser, "errors").is_displayed()

        # Three sets, then a hard answer: the rule asks for a rest before set 4.
        for k in (1, 2, 3):
            enter(browser, "reps-input", "5")
            if k < 3:
                wait(browser, f"set {k + 1}", lambda d, k=k: shown_set(d) == k + 1)
        wait(browser, "the question", lambda d: question_key(d) == (3, 1))
        enter(browser, "pe-input", "8")
        # The server times the rest: the page counts it down until the operator ends it.
        wait(browser, "the rest", lambda d: by_id(d, "rest-panel").is_displayed())
        assert by_id(browser, "notice").is_displayed()
        rest = text(browser, "notice")
        assert "stop_if_pe_at_least" in rest and "before set 4" in rest, rest
        assert "s left" in rest, rest
        left = int(text(browser, "rest-left").split()[0])
        assert 25 <= left <= 30, left
        if shot := os.environ.get("PHYSIO_REST_SCREENSHOT"):
            screenshot(browser, Path(shot))
        assert shown_set(browser) == 3  # no instruction during the rest
        by_id(browser, "end-rest-btn").click()
        wait(browser, "set 4", lambda d: shown_set(d) == 4)
        assert not by_id(browser, "rest-panel").is_displayed()

        # Stop: asks first, then ends the session with a summary.
        by_id(browser, "stop-btn").click()
        wait(browser, "the stop confirmation", lambda d: by_id(d, "stop-confirm").is_displayed())
        by_id(browser, "stop-yes").click()
        wait(browser, "the end summary", ended)


def test_bad_entry_shows_the_server_error_and_the_session_goes_on(
    browser: WebDriver, tmp_path: Path
) -> None:
    """Reps typed as words get the server's error in an alert; a good count then goes on;
    a reload or a second tab joins the same session; without the token the page is refused."""
    listening: dict = {}
    with serve(tmp_path / "log", listening=listening) as url:
        open_page(browser, url)
        enter(browser, "reps-input", "ten")
        wait(browser, "the error", lambda d: by_id(d, "errors").is_displayed())
        assert by_id(browser, "errors").get_attribute("role") == "alert"
        message = text(browser, "error-text")
        assert "ten" in message or "reps" in message, message
        assert shown_set(browser) == 1
        assert by_id(browser, "reps-input").get_attribute("value") == "ten"  # kept, to correct

        enter(browser, "reps-input", "-3")
        wait(browser, "the second error", lambda d: error_count(d) >= 2)
        assert shown_set(browser) == 1

        # A missing IMU recording: the server names the file; still set 1.
        by_id(browser, "imu").find_element(By.TAG_NAME, "summary").click()
        enter(browser, "imu-path", str(tmp_path / "no-such-recording"))
        wait(browser, "the IMU error", lambda d: error_count(d) >= 3)
        assert "no-such-recording" in text(browser, "error-text")
        assert shown_set(browser) == 1

        # Pause and resume through the button: the server's state message flips it.
        by_id(browser, "pause-btn").click()
        wait(browser, "paused", lambda d: text(d, "pause-btn") == "Resume")
        by_id(browser, "pause-btn").click()
        wait(browser, "resumed", lambda d: text(d, "pause-btn") == "Pause")

        enter(browser, "reps-input", text(browser, "instructed-reps"))
        wait(browser, "set 2", lambda d: shown_set(d) == 2)
        assert not by_id(browser, "errors").is_displayed()
        assert by_id(browser, "chart").get_attribute("data-sets") == "1"

        # Reloading the page rejoins the session where it is (no second start, no error).
        browser.refresh()
        wait(browser, "the rejoined set 2", lambda d: shown_set(d) == 2)
        wait(browser, "the history", lambda d: by_id(d, "chart").get_attribute("data-sets") == "1")
        assert not by_id(browser, "errors").is_displayed(), text(browser, "errors")

        # A second tab with the viewer's token watches the same session (it cannot send);
        # a second operator tab is refused while the first is connected.
        first = browser.current_window_handle
        page = url.split("#")[0]
        browser.switch_to.new_window("tab")
        try:
            open_page(browser, f"{page}#token={listening['tokens']['viewer']}")
            assert shown_set(browser) == 2 and not by_id(browser, "reps-input").is_enabled()
            assert "viewer" in text(browser, "session-info")
            browser.switch_to.window(first)
            enter(browser, "reps-input", text(browser, "instructed-reps"))
            wait(browser, "set 3 in the operator's tab", lambda d: shown_set(d) == 3)
            browser.switch_to.window(browser.window_handles[-1])
            wait(browser, "set 3 in the viewer's tab", lambda d: shown_set(d) == 3)
            # The operator's token again (a query part makes it a new page, not a jump to a
            # #fragment of this one): refused.
            browser.get(f"{page}?tab=2#token={listening['tokens']['operator']}")
            wait(browser, "the refusal", lambda d: by_id(d, "errors").is_displayed())
            assert "already connected" in text(browser, "error-text")
            assert text(browser, "connection") == "refused"
        finally:
            browser.close()
            browser.switch_to.window(first)
        assert by_id(browser, "chart").get_attribute("data-sets") == "2"

        # Without the session token, or with a wrong one, the page cannot join.
        browser.get(page)
        wait(browser, "the missing-token alert", lambda d: by_id(d, "errors").is_displayed())
        assert "token" in text(browser, "error-text")
        browser.get(page + "?tab=3#token=wrong")
        wait(browser, "the refusal", lambda d: by_id(d, "errors").is_displayed())
        assert shown_set(browser) == 0


def test_simulated_session_shows_every_set_and_the_summary(
    browser: WebDriver, tmp_path: Path
) -> None:
    """``--simulate``: the page starts it, the patient model plays all sets; the page shows
    them in the chart and the summary, with the operator's entry fields disabled, and the
    carried last-session PE in the session line; the page leaves at the end and the server
    stops by itself."""
    log_dir = tmp_path / "log"
    running: list[subprocess.Popen] = []
    with serve(log_dir, "--simulate", "--last-pe", "2.5", running=running) as url:
        browser.get(url)
        wait(browser, "the end summary", ended, timeout=FIRST)
        assert text(browser, "summary-sets") == str(N_SETS)
        assert by_id(browser, "chart").get_attribute("data-sets") == str(N_SETS)
        assert "simulated" in text(browser, "session-info")
        assert "last session's mean PE 2.5" in text(browser, "session-info")
        assert not by_id(browser, "reps-input").is_enabled()
        assert not by_id(browser, "errors").is_displayed(), text(browser, "errors")
        assert len(log_records(log_dir, text(browser, "summary-log"))) == N_SETS
        # The page leaves after the end, so the server (waiting for its last client) stops.
        running[0].wait(timeout=WAIT)
        assert running[0].returncode == 0


def test_unreadable_answers_offer_the_tap_scale(browser: WebDriver, tmp_path: Path) -> None:
    """Two answers the robot cannot read: the question comes again, then with the 0-10
    scale; one tap is the score, logged as tapped on the scale. The page shows what was
    counted and heard, and whether it is connected."""
    log_dir = tmp_path / "log"
    with serve(log_dir) as url:
        open_page(browser, url)
        assert text(browser, "connection") == "connected"
        for k in (1, 2, 3):
            enter(browser, "reps-input", text(browser, "instructed-reps"))
            if k < 3:
                wait(browser, f"set {k + 1}", lambda d, k=k: shown_set(d) == k + 1)
        wait(browser, "the question", lambda d: question_key(d) == (3, 1))
        enter(browser, "answer-text", "what is for lunch?")
        wait(browser, "the question again", lambda d: question_key(d) == (3, 2))
        assert not by_id(browser, "scale").is_displayed()
        enter(browser, "answer-text", "mmm the telly")
        wait(browser, "the scale", lambda d: by_id(d, "scale").is_displayed())
        if shot := os.environ.get("PHYSIO_SCALE_SCREENSHOT"):
            screenshot(browser, Path(shot))
        browser.find_element(By.CSS_SELECTOR, "#scale button[data-score='6']").click()
        wait(browser, "set 4", lambda d: shown_set(d) == 4)
        assert "PE 6 heard" in text(browser, "feedback")
        assert "model" not in text(browser, "feedback")
        legend = text(browser, "history")
        assert "counted" in legend and "in the log, not asked" not in legend
    rows = log_records(log_dir, str(log_dir / "session.jsonl"))
    assert rows[2]["reported_pe"] == 6 and rows[2]["reading"] == "scale"
    assert rows[2]["attempts"] == 3


def test_the_pain_heard_is_shown_to_the_operator(browser: WebDriver, tmp_path: Path) -> None:
    """An answer that reports pain: the feedback line shows the score heard and, apart from
    it, the pain and the body part; the set's history bar says so too."""
    log_dir = tmp_path / "log"
    with serve(log_dir, "--interpreter", "rules") as url:
        open_page(browser, url)
        for k in (1, 2, 3):
            enter(browser, "reps-input", text(browser, "instructed-reps"))
            if k < 3:
                wait(browser, f"set {k + 1}", lambda d, k=k: shown_set(d) == k + 1)
        wait(browser, "the question", lambda d: question_key(d) == (3, 1))
        enter(browser, "answer-text", "hard and my knee is killing me")
        wait(browser, "set 4", lambda d: shown_set(d) == 4)
        assert "pain strong (knee)" in text(browser, "feedback")
        bar = browser.find_element(By.CSS_SELECTOR, "#history-svg g.set[data-set='3'] title")
        assert "pain strong (knee)" in bar.get_attribute("textContent")
    rows = log_records(log_dir, str(log_dir / "session.jsonl"))
    assert (rows[2]["pain"], rows[2]["body_part"]) == ("strong", "knee")
