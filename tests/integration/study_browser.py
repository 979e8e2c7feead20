#!/usr/bin/env python3
"""One participant of a `lasyn study serve` study in a real browser, from consent to the code.

Drives Debian's headless Chromium through Debian's chromedriver and python3-selenium, the way a
participant would: clicks and taps on the visible controls, the keyboard for one radio group,
every video watched to its end. On the way it checks what src/study/README.md promises
of the page (the rating form stays locked until the video has ended, seeking forward is undone,
a reload resumes at the same video, each page lays out inside the viewport) and takes a PNG of
every page. Any SEVERE browser console entry (script errors, failed loads, CSP violations)
fails the run.

    study_browser.py --url http://127.0.0.1:PORT/ --screenshots DIR --size 375x667 --name phone
                     [--reload-at-video K]

Prints one JSON object on stdout at the end:
    {"completion_code", "can_play_type", "decoded", "videos", "practice_videos",
     "screenshots", "console_errors", "console_warnings", "seconds", ...}
and exits 1 with a one-line message on stderr at the first failed check (the JSON is printed
then too, with "failure" set, so the caller sees how far it got).
"""

import argparse
import base64
import json
import os
import re
import sys
import time

from selenium import webdriver
from selenium.common.exceptions import StaleElementReferenceException, TimeoutException, WebDriverException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import WebDriverWait

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
# The codecs string of the stimuli: H.264 High profile level 1.0 (64x48 pixels) and AAC-LC.
MP4_TYPE = 'video/mp4; codecs="avc1.64000a, mp4a.40.2"'
VIDEO_TIMEOUT_S = 60   # one ~9 s stimulus, with room for a slow, loaded machine
STEP_TIMEOUT_S = 15    # a page change after one API call
PHONE_MAX_WIDTH = 600  # narrower sizes are emulated as a touch phone (the page's own breakpoint)
TAP_TARGET_PX = 44     # src/study/README.md: tap targets of at least 44 px on a phone
MAX_MESSAGE_SHARE = 0.25  # of the viewport's height, for the sticky message area
# The post-questionnaire's comment: markup and non-ASCII text must come back exactly as typed.
COMMENT = "<b>bold</b> & café ☺"


class CheckFailed(Exception):
    """A check on the page failed; the message says which and what was seen."""


def check(condition, message):
    if not condition:
        raise CheckFailed(message)


class Participant:
    def __init__(self, args):
        self.args = args
        self.width, self.height = parse_size(args.size)
        self.phone = self.width < PHONE_MAX_WIDTH
        self.result = {
            "name": args.name, "size": args.size, "completion_code": None,
            "can_play_type": None, "decoded": False, "video_size": None,
            "videos": 0, "practice_videos": 0, "reloaded_at_video": None,
            "screenshots": [], "console_errors": [], "console_warnings": [],
        }
        self.driver = None

    # ---------- the browser ----------

    def start_browser(self):
        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        for arg in ("--headless=new", "--no-sandbox", "--mute-audio", "--disable-gpu",
                    "--no-first-run", "--disable-extensions", "--disable-dev-shm-usage"):
            options.add_argument(arg)
        if self.phone:
            # Headless Chromium will not make a window narrower than 500 px, and a phone is more
            # than a narrow window anyway: a touch screen, a device pixel ratio of 2, and the
            # viewport <meta> honoured (a page without one would lay out 980 px wide).
            options.add_argument("--window-size=500,%d" % max(self.height, 700))
            options.add_experimental_option("mobileEmulation", {"deviceMetrics": {
                "width": self.width, "height": self.height, "pixelRatio": 2.0, "touch": True}})
        else:
            options.add_argument("--window-size=%d,%d" % (self.width, self.height))
        # The console, every level: SEVERE entries fail the run, the rest are reported.
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        self.driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
        self.driver.set_page_load_timeout(30)

    def js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def collect_console(self):
        """Moves the console entries logged so far into the result (get_log empties the buffer)."""
        try:
            entries = self.driver.get_log("browser")
        except WebDriverException:
            return
        for entry in entries:
            line = "%s: %s" % (entry.get("source", "?"), entry.get("message", ""))
            if entry.get("level") == "SEVERE":
                self.result["console_errors"].append(line)
            elif entry.get("level") == "WARNING":
                self.result["console_warnings"].append(line)

    def check_console(self, where):
        self.collect_console()
        check(not self.result["console_errors"],
              "browser console error(s) by %s: %s" % (where, " | ".join(self.result["console_errors"])))

    # ---------- waiting ----------

    def wait(self, what, condition, timeout=STEP_TIMEOUT_S, poll=0.1):
        try:
            # A page change replaces every element: one found a moment ago may be gone.
            return WebDriverWait(self.driver, timeout, poll_frequency=poll,
                                 ignored_exceptions=(StaleElementReferenceException,)).until(lambda d: condition())
        except TimeoutException:
            raise CheckFailed("timed out after %g s waiting for %s (page step %r, message %r)"
                              % (timeout, what, self.step(), self.message()))

    def step(self):
        return self.js("const m = document.querySelector('#app > main'); return m ? m.dataset.step : null;")

    def progress(self):
        return self.js("const p = document.getElementById('progress'); return p ? p.textContent.trim() : null;")

    def message(self):
        return self.js("const m = document.getElementById('message'); return m ? m.textContent : '(no #message)';")

    def wait_step(self, step):
        self.wait("the %s page" % step, lambda: self.step() == step)
        self.check_no_error_message(step)

    def check_no_error_message(self, where):
        text = self.message()
        check(not text, "the page shows a message on the %s page: %r" % (where, text))

    def find(self, css):
        return self.driver.find_element(By.CSS_SELECTOR, css)

    def tap(self, element):
        """Clicks (on a phone: taps) `element` after scrolling it to the middle of the viewport,
        as a person does: chromedriver would scroll it only to the bottom edge, where the page's
        sticky message area may lie over it."""
        self.js("arguments[0].scrollIntoView({block: 'center', inline: 'nearest'});", element)
        element.click()

    # ---------- pages: layout and screenshots ----------

    def check_layout(self, step, key_css):
        """The page is `step`, its key control is shown and fits the viewport, nothing scrolls
        sideways (the commonest way a page breaks on a phone)."""
        check(self.step() == step, "expected the %s page, the page is %r" % (step, self.step()))
        key = self.find(key_css)
        check(key.is_displayed(), "%s is not displayed on the %s page" % (key_css, step))
        inner_width = self.js("return window.innerWidth;")
        # A phone lays a page that is too wide out wider than the screen and shows it zoomed
        # out (so it does not scroll sideways): that shows as a wider window.innerWidth.
        check(inner_width == self.width, "the %s page is laid out %s px wide on a %d px screen: "
              "something in it is too wide" % (step, inner_width, self.width))
        rect = key.rect
        check(rect["x"] >= 0 and rect["x"] + rect["width"] <= inner_width,
              "%s on the %s page reaches outside the %d px viewport: %s" % (key_css, step, inner_width, rect))
        scroll_width, client_width = self.js(
            "const e = document.documentElement; return [e.scrollWidth, e.clientWidth];")
        check(scroll_width <= client_width, "the %s page scrolls sideways: scrollWidth %d > clientWidth %d"
              % (step, scroll_width, client_width))
        if self.phone and key.tag_name == "button":
            check(rect["height"] >= TAP_TARGET_PX and rect["width"] >= TAP_TARGET_PX,
                  "%s on the %s page is a tap target of only %gx%g px" % (key_css, step, rect["width"], rect["height"]))

    def screenshot(self, label):
        """A PNG of the whole page (not only the viewport: a questionnaire is taller than a phone)."""
        path = os.path.join(self.args.screenshots, "%s-%s.png" % (self.args.name, label))
        metrics = self.driver.execute_cdp_cmd("Page.getLayoutMetrics", {})
        content = metrics["cssContentSize"]
        shot = self.driver.execute_cdp_cmd("Page.captureScreenshot", {
            "format": "png", "captureBeyondViewport": True,
            "clip": {"x": 0, "y": 0, "width": max(content["width"], self.width),
                     "height": max(content["height"], self.height), "scale": 1}})
        with open(path, "wb") as out:
            out.write(base64.b64decode(shot["data"]))
        self.result["screenshots"].append(path)
        return path

    def page(self, step, key_css, label=None):
        """Checks and photographs one page."""
        self.check_layout(step, key_css)
        self.screenshot(label or step)
        self.check_console("the %s page" % (label or step))

    # ---------- the steps ----------

    def consent(self):
        self.driver.get(self.args.url)
        self.wait_step("consent")
        self.page("consent", "#consent-agree")
        self.tap(self.find("#consent-agree"))
        self.wait_step("pre_questionnaire")
        # The page keeps the session token in its URL so that a reopened tab resumes.
        match = re.search(r"[?&]t=([0-9a-f]{32})(&|$)", self.driver.current_url)
        check(match, "no session token in the URL after consent: %s" % self.driver.current_url)
        self.token = match.group(1)

    def choose(self, name, value):
        """Taps the label of radio `name`=`value`, as a participant does (the label is the target)."""
        radio = self.find('input[type=radio][name="%s"][value="%s"]' % (name, value))
        self.tap(self.find('label[for="%s"]' % radio.get_attribute("id")))
        check(radio.is_selected(), "tapping the label of %s=%s did not select it" % (name, value))

    def submit_questionnaire(self, which, next_step):
        self.tap(self.find("#questionnaire-submit"))
        self.wait("the %s-questionnaire to be accepted" % which,
                  lambda: self.step() == next_step or self.message())
        self.wait_step(next_step)

    def pre_questionnaire(self):
        self.page("pre_questionnaire", "#questionnaire-submit")
        # An empty form is refused on the page, with a visible message, and stays.
        self.tap(self.find("#questionnaire-submit"))
        self.wait("the required-field message", lambda: "please answer" in self.message().lower())
        check(self.step() == "pre_questionnaire", "an empty questionnaire was sent on")
        # The message area sticks to the bottom of the viewport while the participant corrects
        # the form: it must leave most of the screen to the form.
        covered = self.js("return document.getElementById('message').getBoundingClientRect().height / window.innerHeight;")
        check(covered <= MAX_MESSAGE_SHARE, "the required-field message covers %.0f%% of the viewport" % (100 * covered))
        self.screenshot("pre_questionnaire-refused")

        age = self.find('input[name="age"]')
        check(age.get_attribute("type") == "number" and age.get_attribute("min") == "15"
              and age.get_attribute("max") == "99", "the age field is not a number input from 15 to 99")
        self.tap(age)
        age.send_keys("34")
        # The keyboard alone for the gender group: Tab from the age box lands on its first radio,
        # Space checks it, an arrow key moves the choice on to the next option.
        age.send_keys(Keys.TAB)
        active = self.driver.switch_to.active_element
        check(active.get_attribute("name") == "gender",
              "Tab from the age field went to %r, not the gender radios" % active.get_attribute("name"))
        active.send_keys(Keys.SPACE)
        self.driver.switch_to.active_element.send_keys(Keys.ARROW_DOWN)
        chosen = self.js("const r = document.querySelector('input[name=gender]:checked'); return r && r.value;")
        check(chosen == "male", "Space then Arrow Down in the gender group chose %r, not 'male'" % chosen)
        for name, value in (("audio_expert", "no"), ("image_expert", "yes"),
                            ("laughter_research", "no"), ("listening", "headphones")):
            self.choose(name, value)
        self.submit_questionnaire("pre", "instructions")

    def instructions(self):
        self.page("instructions", "#instructions-start")
        self.tap(self.find("#instructions-start"))
        self.wait_step("video")

    def video_state(self):
        return self.js("""
            const v = document.getElementById('stimulus');
            return {ended: v.ended, paused: v.paused, time: v.currentTime, duration: v.duration,
                    width: v.videoWidth, height: v.videoHeight, ready: v.readyState,
                    error: v.error ? v.error.code + ' ' + v.error.message : null};""")

    def video_id(self):
        """The stimulus's id, from its URL /video/ID?t=TOKEN."""
        src = self.js("return document.getElementById('stimulus').getAttribute('src') || '';")
        match = re.search(r"/video/([^/?#]+)", src)
        return match.group(1) if match else src

    def check_locked(self, where):
        radios = self.driver.find_elements(By.CSS_SELECTOR, "#rating-form input[type=radio]")
        check(radios, "the rating form has no radios")
        check(all(not r.is_enabled() for r in radios), "a rating radio is enabled %s" % where)
        check(not self.find("#rating-submit").is_enabled(), "#rating-submit is enabled %s" % where)
        # Tapping a scale point of the locked form must not choose it.
        self.tap(self.find("#rating-form label.choice"))
        check(not self.js("return !!document.querySelector('#rating-form input:checked');"),
              "a tap chose a rating %s" % where)

    def play_until_running(self, label):
        """Presses Play and waits for playback to advance; returns the video's state then."""
        self.tap(self.find("#play"))
        self.wait("%s to play (currentTime advancing)" % label,
                  lambda: (lambda s: s["error"] or (s["time"] > 0.5 and not s["paused"]))(self.video_state()),
                  timeout=VIDEO_TIMEOUT_S)
        state = self.video_state()
        check(not state["error"], "%s failed to play: media error %s" % (label, state["error"]))
        return state

    def check_seek_is_undone(self, label):
        """A jump far ahead (as a participant's seek would be) is put back to what was played."""
        before = self.video_state()
        target = max(before["duration"] - 0.5, before["time"] + 5)
        self.js("arguments[0].currentTime = arguments[1];", self.find("#stimulus"), target)
        # The page answers the 'seeking' event at once; give the seek time to settle either way.
        time.sleep(0.6)
        after = self.video_state()
        # target is at least 5 s past `before`: a time 2 s short of it is one the seek did not
        # reach, however long a loaded machine took between the two reads.
        check(not after["ended"] and after["time"] < target - 2,
              "%s: a seek to %.1f s was not undone (at %.1f s before, %.1f s after, ended %s)"
              % (label, target, before["time"], after["time"], after["ended"]))

    def one_video(self, expected_label, practice, number):
        self.wait("the progress line %r" % expected_label,
                  lambda: self.progress() == expected_label)
        video = self.find("#stimulus")
        check(video.get_attribute("controls") is None, "the video shows the browser's controls")
        check(video.get_attribute("playsinline") is not None, "the video lacks playsinline")
        check(self.js("""const e = new MouseEvent('contextmenu', {bubbles: true, cancelable: true});
                         return !arguments[0].dispatchEvent(e);""", video),
              "the video's context menu is not suppressed")
        if self.result["can_play_type"] is None:
            self.result["can_play_type"] = self.js("return arguments[0].canPlayType(arguments[1]);", video, MP4_TYPE)
        slug = ("practice%d" if practice else "video%d") % number
        self.check_locked("before %s has played" % expected_label)

        state = self.play_until_running(expected_label)
        # Decoded: frames of the real size (64x48) and time moving; canPlayType alone is a guess.
        self.result["decoded"] = state["width"] > 0 and state["time"] > 0
        self.result["video_size"] = [state["width"], state["height"]]
        check(self.result["decoded"], "%s did not decode: %s" % (expected_label, state))
        self.check_locked("while %s plays" % expected_label)
        self.check_seek_is_undone(expected_label)
        self.page("video", "#play", slug + "-playing")

        if not practice and number == self.args.reload_at_video:
            self.reload_mid_video(expected_label)

        self.wait("%s to end" % expected_label, lambda: self.video_state()["ended"],
                  timeout=VIDEO_TIMEOUT_S, poll=0.25)
        self.wait("the rating form to unlock after %s" % expected_label,
                  lambda: all(r.is_enabled() for r in
                              self.driver.find_elements(By.CSS_SELECTOR, "#rating-form input[type=radio]")))
        check(self.find("#play").text.strip() == "Play again",
              "the play button says %r after the end" % self.find("#play").text)
        # Distinct scores per video and question, so that a rating stored against the wrong
        # video or question would show in the export.
        questions = self.js("""return [...new Set([...document.querySelectorAll('#rating-form input[type=radio]')]
                                   .map((r) => r.name))];""")
        check(len(questions) >= 1, "the rating form has no questions")
        check(not self.find("#rating-submit").is_enabled(), "#rating-submit is enabled before any rating")
        for i, question in enumerate(questions):
            self.choose(question, str((number + i + (2 if practice else 0)) % 5))
        self.wait("#rating-submit to be enabled", lambda: self.find("#rating-submit").is_enabled())
        self.page("video", "#rating-submit", slug + "-rated")
        self.tap(self.find("#rating-submit"))
        self.wait("the page after %s" % expected_label,
                  lambda: self.message() or self.step() != "video"
                  or self.progress() != expected_label)
        self.check_no_error_message("video")

    def reload_mid_video(self, expected_label):
        """driver.refresh() halfway through: the participant comes back to the same video, with
        the same session, and the form locked again (the server has no 'ended' for it)."""
        self.wait("%s to play halfway" % expected_label,
                  lambda: (lambda s: s["ended"] or s["time"] >= s["duration"] / 2)(self.video_state()),
                  timeout=VIDEO_TIMEOUT_S, poll=0.1)
        check(not self.video_state()["ended"], "%s had ended before the reload" % expected_label)
        before = self.video_id()
        self.collect_console()
        self.driver.refresh()
        self.wait_step("video")
        self.wait("the progress line %r after the reload" % expected_label,
                  lambda: self.progress() == expected_label)
        check(self.video_id() == before, "after the reload %s shows video %s, not %s"
              % (expected_label, self.video_id(), before))
        check(("t=" + self.token) in self.driver.current_url,
              "the session token changed on reload: %s" % self.driver.current_url)
        self.result["reloaded_at_video"] = self.args.reload_at_video
        self.check_locked("after the reload in %s" % expected_label)
        self.play_until_running(expected_label + " (after the reload)")
        self.page("video", "#play", "video%d-after-reload" % self.args.reload_at_video)

    def videos(self):
        while self.step() == "video":
            label = self.progress()
            match = re.fullmatch(r"(Practice video|Video) (\d+) of (\d+)", label)
            check(match, "unexpected progress line %r" % label)
            practice = match.group(1) == "Practice video"
            number = int(match.group(2))
            expected = self.result["practice_videos" if practice else "videos"] + 1
            check(number == expected, "%r, expected number %d" % (label, expected))
            self.one_video(label, practice, number)
            self.result["practice_videos" if practice else "videos"] += 1
        check(self.result["videos"] > 0, "no test video was shown")
        if self.args.reload_at_video:
            check(self.result["reloaded_at_video"] == self.args.reload_at_video,
                  "there was no test video %d to reload in" % self.args.reload_at_video)
        self.wait_step("post_questionnaire")

    def post_questionnaire(self):
        self.page("post_questionnaire", "#questionnaire-submit")
        for name, value in (("head_motion", "sometimes"), ("eyes", "often"),
                            ("synchrony", "never"), ("sound", "sometimes")):
            self.choose(name, value)
        comment = self.find('textarea[name="comment"]')
        self.tap(comment)
        comment.send_keys(COMMENT)
        typed = self.js("return arguments[0].value;", comment)
        check(typed == COMMENT, "the comment box holds %r, not %r" % (typed, COMMENT))
        self.screenshot("post_questionnaire-filled")
        self.submit_questionnaire("post", "done")

    def done(self):
        code = self.find("#completion-code")
        self.wait("the completion code", lambda: code.text.strip() != "")
        self.result["completion_code"] = code.text.strip()
        # A code broken over two lines (at a hyphen, say) is easily copied wrongly.
        lines = self.js("""const range = document.createRange();
                           range.selectNodeContents(arguments[0]);
                           return new Set([...range.getClientRects()].map((r) => Math.round(r.top))).size;""", code)
        check(lines == 1, "the completion code is broken over %d lines" % lines)
        self.page("done", "#completion-code")

    def run(self):
        started = time.monotonic()
        self.start_browser()
        try:
            self.consent()
            self.pre_questionnaire()
            self.instructions()
            self.videos()
            self.post_questionnaire()
            self.done()
            self.check_console("the end")
        finally:
            self.collect_console()
            self.result["seconds"] = round(time.monotonic() - started, 1)
            self.driver.quit()


def parse_size(text):
    match = re.fullmatch(r"(\d+)x(\d+)", text)
    if not match:
        raise SystemExit("--size must be WIDTHxHEIGHT, e.g. 1280x800, not %r" % text)
    return int(match.group(1)), int(match.group(2))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--url", required=True, help="the study's address, http://127.0.0.1:PORT/")
    parser.add_argument("--screenshots", required=True, help="folder for NAME-STEP.png")
    parser.add_argument("--size", required=True, help="viewport WIDTHxHEIGHT in CSS pixels")
    parser.add_argument("--name", required=True, help="prefix of the screenshots")
    parser.add_argument("--reload-at-video", type=int, default=0, metavar="K",
                        help="reload the page halfway through test video K")
    args = parser.parse_args()
    os.makedirs(args.screenshots, exist_ok=True)

    participant = Participant(args)
    failure = None
    try:
        participant.run()
    except CheckFailed as err:
        failure = str(err)
    except WebDriverException as err:
        failure = "webdriver: %s" % (err.msg or err).strip().splitlines()[0]
    if failure:
        participant.result["failure"] = failure
    # ASCII with \u escapes: the caller's locale may not be UTF-8.
    print(json.dumps(participant.result, indent=1))
    if failure:
        print("study_browser.py (%s, %s): %s" % (args.name, args.size, failure), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
