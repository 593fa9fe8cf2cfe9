// physio operator page: speaks the `physio serve` JSON protocol over the session WebSocket.
// Plain script, no build step, nothing downloaded. See docs/runtime.md for the messages.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);
  // The token is in the address's #fragment (a browser never sends it to the server); the
  // page sends it as its first message.
  const token = new URLSearchParams(window.location.hash.slice(1)).get("token") ||
    new URLSearchParams(window.location.search).get("token") || "";
  const state = {
    ws: null,
    ended: false,
    paused: false,
    nSets: 0,
    history: new Map(), // set -> {set, instructed_reps, observed_reps, reported_pe, shield}
    asked: new Set(), // sets whose PE was asked (and heard) on this page
    reconnectDelay: 250,
    failures: 0,
    simulate: false,
    focus: null,
    countdown: 0,
    startTimer: 0,
    afterError: false, // the last message was an error: the next one repeats a prompt
    pending: [],
    role: "",
    prompt: 0, // the set the server waits on (sent as `set`, so a stale click is refused)
    ids: 0,
    lastHeard: 0, // when the server last sent anything (its heartbeats included)
    watchdog: 0,
    restTimer: 0,
  };

  // -- showing things --------------------------------------------------------------------

  function text(id, value) {
    const el = $(id);
    if (el) el.textContent = value === null || value === undefined || value === "" ? "–" : String(value);
  }

  function setState(name) {
    document.body.dataset.state = name;
  }

  function connection(label, kind) {
    const el = $("connection");
    el.textContent = label;
    el.dataset.kind = kind || "";
  }

  function showError(message) {
    $("error-text").textContent = message;
    $("errors").hidden = false;
    $("errors").dataset.count = String(Number($("errors").dataset.count || 0) + 1);
  }

  function clearError() {
    $("errors").hidden = true;
    $("error-text").textContent = "";
  }

  function stopCountdown() {
    clearInterval(state.countdown);
    state.countdown = 0;
  }

  // Pain is read apart from the score ("pain strong (knee)"): shown so the operator can act
  // on it; nothing when none was heard.
  function painText(m) {
    if (!m.pain || m.pain === "none") return "";
    return `, pain ${m.pain}${m.body_part ? ` (${m.body_part})` : ""}`;
  }

  // The set's range of motion and where it came from ("ROM 104° (imu)"): a shrinking range
  // is a fatigue sign the exertion score can miss; nothing when none was measured.
  function romText(m) {
    if (m.rom === null || m.rom === undefined) return "";
    return `, ROM ${Math.round(m.rom)}°${m.rom_source ? ` (${m.rom_source})` : ""}`;
  }

  function notice(message) {
    const el = $("notice");
    el.textContent = message;
    el.hidden = !message;
  }

  // -- sending ---------------------------------------------------------------------------

  // `fields` are emptied once the server takes the message (the session moves on); after an
  // error they keep what was typed, to be corrected.
  function send(message, fields) {
    if (!state.ws || state.ws.readyState !== WebSocket.OPEN) {
      showError("Not connected to the session server: the message was not sent.");
      return false;
    }
    state.ids += 1;
    const full = { id: `page-${Date.now().toString(36)}-${state.ids}`, ...message };
    if (["observation", "answer", "override"].includes(full.type) && state.prompt) full.set = state.prompt;
    state.ws.send(JSON.stringify(full));
    state.pending = fields || [];
    return true;
  }

  function taken() {
    state.pending.forEach((id) => {
      const el = $(id);
      if (el.type === "checkbox") el.checked = false;
      else el.value = "";
    });
    state.pending = [];
  }

  // A whole number typed in a field goes as a number; anything else goes as typed, so the
  // server (the one place that validates) can name the problem in its error message.
  function asInteger(raw) {
    const s = raw.trim();
    return /^[-+]?\d+$/.test(s) ? Number(s) : s;
  }

  function asNumber(raw) {
    const s = raw.trim().replace(",", ".");
    return /^[-+]?(\d+\.?\d*|\.\d+)$/.test(s) ? Number(s) : s;
  }

  function onSubmit(formId, handler) {
    $(formId).addEventListener("submit", (event) => {
      event.preventDefault();
      handler();
    });
  }

  // A form sent from one typed field: an empty field is named in words, else the message
  // made of it goes (the field, and the form's ``others``, cleared once the server takes it).
  function onFieldSubmit(formId, fieldId, whenEmpty, message, others = []) {
    onSubmit(formId, () => {
      const raw = $(fieldId).value;
      if (!raw.trim()) {
        showError(whenEmpty);
        return;
      }
      send(message(raw), [fieldId, ...others]);
    });
  }

  onFieldSubmit(
    "reps-form",
    "reps-input",
    "Counted reps: type the number of reps the patient did.",
    (raw) => ({ type: "observation", reps: asInteger(raw) }),
  );
  onFieldSubmit(
    "imu-form",
    "imu-path",
    "IMU recording: type the path of an x-IMU3 recording on the server's machine.",
    (raw) => ({ type: "observation", imu: raw.trim() }),
  );
  onFieldSubmit(
    "answer-form",
    "answer-text",
    "Patient's answer: type what the patient said, or send a PE score.",
    (raw) => ({ type: "answer", text: raw }),
  );
  onFieldSubmit(
    "pe-form",
    "pe-input",
    "PE score: type a number from 0 to 10.",
    (raw) => ({ type: "answer", pe: asNumber(raw), via: "typed" }),
  );

  // The 0-10 scale the server offers after answers it could not read: one tap is the score.
  $("scale").addEventListener("click", (event) => {
    const button = event.target.closest("button[data-score]");
    if (!button || button.disabled) return;
    send({ type: "answer", pe: Number(button.dataset.score), via: "scale" });
  });

  $("end-rest-btn").addEventListener("click", () => {
    send({ type: "end_rest" });
  });

  onFieldSubmit(
    "override-form",
    "override-reps",
    "Override: type the reps to instruct for this set.",
    (raw) => ({ type: "override", reps: asInteger(raw), confirm: $("override-confirm").checked }),
    ["override-confirm"],
  );

  $("pause-btn").addEventListener("click", () => {
    send({ type: state.paused ? "resume" : "pause" });
  });

  $("stop-btn").addEventListener("click", () => {
    $("stop-confirm").hidden = false;
    $("stop-yes").focus();
  });
  $("stop-no").addEventListener("click", () => {
    $("stop-confirm").hidden = true;
  });
  $("stop-yes").addEventListener("click", () => {
    $("stop-confirm").hidden = true;
    send({ type: "quit" });
  });
  $("error-dismiss").addEventListener("click", clearError);

  // -- receiving -------------------------------------------------------------------------

  const handlers = {
    hello(m) {
      state.nSets = m.n_sets || 0;
      state.role = m.role || "";
      document.body.dataset.role = state.role;
      const plan = String(m.plan || "").split("/").pop();
      const who = m.simulate ? `${m.profile} on a ${m.pattern} day` : `patient ${m.patient_id} (${m.profile})`;
      const bits = [plan, who, m.policy].filter(Boolean);
      $("session-info").title = `plan ${m.plan}`;
      let info = bits.join(" · ");
      if (m.session) info += ` — session ${m.session}`;
      if (m.resumed) info += " (resumed)";
      if (m.simulate) info += " (simulated patient)";
      if (typeof m.expected_minutes === "number") info += ` — about ${Math.round(m.expected_minutes)} min`;
      if (typeof m.last_pe === "number") info += ` — last session's mean PE ${m.last_pe.toFixed(1)}`;
      if (state.role === "viewer") info += " — watching (viewer)";
      $("session-info").textContent = info;
      text("n-sets", m.n_sets);
      state.history.clear();
      (m.history || []).forEach((h) => state.history.set(h.set, h));
      state.simulate = Boolean(m.simulate);
      setPaused(Boolean(m.paused));
      drawHistory();
    },

    instruction(m) {
      setState("instruction");
      state.prompt = m.set;
      stopRest();
      $("instruction").dataset.set = String(m.set);
      text("set-number", m.set);
      text("n-sets", m.n_sets || state.nSets);
      text("phase", m.phase);
      text("block", m.block);
      text("set-in-block", m.set_in_block);
      text("exercise", m.exercise);
      text("mode", m.mode);
      text("goal-reps", m.goal_reps);
      text("side", m.side);
      text("sensors", m.sensors);
      text("instructed-reps", m.instructed_reps);
      text("source", m.source === "override" ? "operator override" : m.source);
      const shielded = Boolean(m.shield);
      $("shield-note").hidden = !shielded;
      text("requested-reps", m.requested_reps);
      text("shield-rule", m.shield);
      const confirmed = m.shield === "confirmed_override";
      $("shield-who").textContent = m.source === "override" ? "The operator" : "The policy";
      $("shield-pre").textContent = confirmed
        ? "outside the safety limits, confirmed: logged as"
        : "the safety limit";
      $("shield-post").textContent = confirmed ? "." : `changed it to ${m.instructed_reps}.`;
      const lim = m.limits || {};
      const lo = lim.min_reps ?? "–";
      const hi = lim.max_reps ?? "–";
      text("limits", lim.min_reps === undefined && lim.max_reps === undefined ? "" : `${lo}–${hi} reps`);
      $("override-reps").placeholder = lim.max_reps === undefined ? "" : `${lo}–${hi} within the limits`;
      text("utterance", m.utterance);
      text("caption", m.caption);
      text("animation", m.animation);
      text("demonstration", m.demonstration);
      text("robot-action", m.robot_action);
      $("question").hidden = true;
      $("question").dataset.set = "";
      const focused = document.activeElement;
      if (!focused || focused === document.body || focused.closest("#question")) state.focus = "reps-input";
      if (m.instructed_reps === 0) notice(`Set ${m.set} is skipped by the safety limit ${m.shield}.`);
    },

    question(m) {
      setState("question");
      state.prompt = m.set;
      state.asked.add(m.set);
      $("scale").hidden = true;
      $("question").hidden = false;
      $("question").dataset.set = String(m.set);
      $("question").dataset.attempt = String(m.attempt || 1);
      text("question-text", m.text);
      $("question-attempt").textContent = m.attempt > 1 ? `(again: attempt ${m.attempt})` : "";
      state.focus = "answer-text";
    },

    scale(m) {
      setState("question");
      $("question").hidden = false;
      $("scale").hidden = false;
      text("scale-text", m.text);
      document.querySelectorAll("#scale button[data-score]").forEach((b) => {
        b.title = (m.labels || {})[b.dataset.score] || "";
      });
    },

    feedback(m) {
      state.history.set(m.set, m);
      $("scale").hidden = true;
      let line = `Set ${m.set}: ${m.observed_reps} of ${m.instructed_reps} reps counted`;
      if (m.reported_pe !== null && m.reported_pe !== undefined) line += `, PE ${m.reported_pe} heard`;
      line += painText(m);
      line += romText(m);
      // A simulated session's model reward; a live one has none (no hidden baseline).
      if (m.reward !== null && m.reward !== undefined) line += `, model reward ${fmt(m.reward)}`;
      if (m.utterance) line += ` — “${m.utterance}”`;
      text("feedback", line);
      $("question").hidden = true;
      stopCountdown();
      notice("");
      drawHistory();
    },

    rest(m) {
      const skipped = (m.skipped_sets || []).length ? ` Sets skipped: ${m.skipped_sets.join(", ")}.` : "";
      // The server times the rest; this counts down to its end (the clocks may differ by a
      // little, so the countdown runs from now for the seconds left at the server).
      const left0 = m.ends_at && m.started_at ? (Date.parse(m.ends_at) - Date.parse(m.started_at)) / 1000 : m.seconds || 0;
      const until = Date.now() + left0 * 1000;
      const scheduled = { between_sets: "the plan's rest between sets", between_blocks: "the plan's rest between blocks" };
      const why = scheduled[m.rule] || `safety limit ${m.rule}`;
      const show = () => {
        const left = Math.max(0, Math.ceil((until - Date.now()) / 1000));
        const clock = left > 0 ? `${left} s left` : "rest over";
        notice(`Rest ${m.seconds || 0} s before set ${m.set} (${why}): ${clock}. ` +
          `${m.utterance || ""}${skipped}`);
        if (left === 0) stopCountdown();
      };
      stopCountdown();
      show();
      state.countdown = setInterval(show, 1000);
      if ((m.skipped_sets || []).length === 0 && (m.seconds || 0) > 0) {
        setState("rest");
        state.prompt = m.set;
        $("rest-panel").hidden = false;
        text("rest-left", `${Math.ceil(left0)} s`);
        clearInterval(state.restTimer);
        state.restTimer = setInterval(() => {
          text("rest-left", `${Math.max(0, Math.ceil((until - Date.now()) / 1000))} s`);
        }, 250);
      }
      // A skipped set is done with nothing instructed; the chart shows it with its rule.
      (m.skipped_sets || []).forEach((k) => {
        state.history.set(k, { set: k, instructed_reps: 0, observed_reps: 0, reported_pe: null, shield: m.rule });
      });
      drawHistory();
    },

    rest_end(m) {
      stopRest();
      stopCountdown();
      notice(m.ended_by === "operator" ? "The operator ended the rest." : "");
    },

    reminder(m) {
      notice(`Set ${m.set}: nothing for ${m.waited_seconds} s; the robot reminds: “${m.utterance}”`);
    },

    operator(m) {
      showError(m.text);
    },

    ack() {},

    pong() {},

    heartbeat() {},

    stop(m) {
      notice(`The safety limit ${m.rule} ended the session at set ${m.set}. ${m.utterance || ""}`);
    },

    state(m) {
      setPaused(Boolean(m.paused));
    },

    end(m) {
      state.ended = true;
      setState("ended");
      $("summary").hidden = false;
      text("summary-sets", m.sets_skipped ? `${m.sets_done} (and ${m.sets_skipped} skipped)` : m.sets_done);
      $("summary-reward-row").hidden = m.total_reward === null || m.total_reward === undefined;
      text("summary-reward", fmt(m.total_reward));
      text("summary-shield", m.shield_activations);
      text("summary-log", m.log);
      $("question").hidden = true;
      connection("session ended", "ended");
      // Leave, so that the server (which waits for its last client) can stop.
      if (state.ws) state.ws.close(1000, "the session has ended");
    },

    error(m) {
      const got = m.received ? ` (received: ${m.received})` : "";
      showError(`${m.error || "error"}${got}`);
    },
  };

  function setPaused(paused) {
    state.paused = paused;
    const b = $("pause-btn");
    b.textContent = paused ? "Resume" : "Pause";
    b.setAttribute("aria-pressed", String(paused));
    document.body.classList.toggle("paused", paused);
    if (!state.ended) connection(paused ? "paused" : "connected", paused ? "paused" : "ok");
  }

  function stopRest() {
    clearInterval(state.restTimer);
    state.restTimer = 0;
    $("rest-panel").hidden = true;
  }

  function fmt(x) {
    return typeof x === "number" ? String(Math.round(x * 100) / 100) : String(x ?? "–");
  }

  // The last messages received, for a look from the browser's console (and the tests).
  const received = [];
  window.physioOperator = { received };

  function receive(event) {
    state.lastHeard = Date.now();
    if (!state.ended) connection(state.paused ? "paused" : "connected", state.paused ? "paused" : "ok");
    let m;
    try {
      m = JSON.parse(event.data);
      received.push(m.type);
      if (received.length > 200) received.shift();
    } catch (e) {
      showError(`The server sent something that is not JSON: ${String(event.data).slice(0, 80)}`);
      return;
    }
    // A joining client gets `hello`, then (once the session has started) what is waiting.
    // A `hello` with nothing after it is a session not started yet: this page starts it.
    clearTimeout(state.startTimer);
    if (m.type === "hello") state.startTimer = setTimeout(autoStart, 200);
    const h = handlers[m.type];
    // After an error the server sends again what it waits on (the instruction, the
    // question, ...): that repeat is not progress, so the error and what was typed stay.
    const repeat = state.afterError && m.type !== "error";
    state.afterError = m.type === "error";
    if (h) {
      if (m.type !== "error" && !repeat) clearErrorOnProgress(m.type);
      if (m.type === "error") {
        const first = state.pending.map($).find((el) => el.type === "text");
        if (first && !first.disabled) first.select();
        state.pending = [];
      } else if (!repeat && ["instruction", "question", "feedback", "end"].includes(m.type)) {
        taken();
      }
      h(m);
    }
    updateControls();
    if (state.focus) {
      $(state.focus).focus();
      state.focus = null;
    }
  }

  // Only what the server can take now is enabled: the count (and an override) while a set
  // is instructed, the answer while the question waits; nothing while paused or over.
  function updateControls() {
    const phase = document.body.dataset.state;
    const live = Boolean(state.ws) && !state.ended && !state.simulate && state.role !== "viewer";
    const entry = live && !state.paused;
    const disable = (ids, off) => ids.forEach((id) => {
      $(id).disabled = off;
    });
    disable(["reps-input", "reps-send", "imu-path", "imu-send", "override-reps", "override-confirm",
      "override-send"],
      !(entry && phase === "instruction"));
    disable(["answer-text", "answer-send", "pe-input", "pe-send"], !(entry && phase === "question"));
    document.querySelectorAll("#scale button").forEach((b) => { b.disabled = !(entry && phase === "question"); });
    disable(["end-rest-btn"], !(entry && phase === "rest"));
    disable(["pause-btn"], !live);
    disable(["stop-btn", "stop-yes", "stop-no"], !live);
    if (!live) $("stop-confirm").hidden = true;
  }

  function autoStart() {
    if (state.ended) return;
    send({ type: "start" });
  }

  // An error stays visible until the session moves on (or it is dismissed).
  function clearErrorOnProgress(type) {
    if (type === "instruction" || type === "feedback" || type === "question" || type === "end") clearError();
  }

  // -- history chart (inline SVG) -----------------------------------------------------------

  const SVG = "http://www.w3.org/2000/svg";

  function el(name, attrs, parent) {
    const e = document.createElementNS(SVG, name);
    Object.entries(attrs).forEach(([k, v]) => e.setAttribute(k, String(v)));
    if (parent) parent.appendChild(e);
    return e;
  }

  function drawHistory() {
    const rows = Array.from(state.history.values()).sort((a, b) => a.set - b.set);
    const n = Math.max(state.nSets, rows.length ? rows[rows.length - 1].set : 0, 1);
    const W = 900;
    const H = 220;
    const pad = { l: 32, r: 32, t: 20, b: 26 };
    const maxReps = Math.max(
      10,
      ...rows.map((r) => Math.max(r.instructed_reps || 0, r.observed_reps || 0)),
    );
    const iw = W - pad.l - pad.r;
    const ih = H - pad.t - pad.b;
    const slot = iw / n;
    const y = (v) => pad.t + ih - (v / maxReps) * ih;
    const yPe = (v) => pad.t + ih - (v / 10) * ih;

    const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, width: "100%", id: "history-svg" });
    el("title", {}, svg).textContent = "Instructed vs counted reps and heard PE per set";
    // axes and grid
    for (let v = 0; v <= maxReps; v += maxReps > 20 ? 5 : 2) {
      el("line", { x1: pad.l, x2: W - pad.r, y1: y(v), y2: y(v), class: "grid" }, svg);
      el("text", { x: pad.l - 4, y: y(v) + 3, class: "axis", "text-anchor": "end" }, svg).textContent = v;
    }
    for (let v = 0; v <= 10; v += 5) {
      el("text", { x: W - pad.r + 4, y: yPe(v) + 3, class: "axis pe" }, svg).textContent = v;
    }
    el("text", { x: 2, y: H - 8, class: "axis" }, svg).textContent = "set";
    el("text", { x: pad.l - 4, y: 10, class: "axis", "text-anchor": "end" }, svg).textContent = "reps";
    el("text", { x: W - pad.r + 4, y: 10, class: "axis pe" }, svg).textContent = "PE";

    const bw = Math.max(2, slot * 0.36);
    // Only what the robot counted and heard: a live session has no model PE to show.
    const heard = [];
    rows.forEach((r) => {
      const x0 = pad.l + (r.set - 1) * slot + slot / 2;
      const g = el("g", { class: "set", "data-set": r.set }, svg);
      const hasPe = r.reported_pe !== null && r.reported_pe !== undefined;
      el("title", {}, g).textContent =
        `Set ${r.set}: instructed ${r.instructed_reps}, counted ${r.observed_reps}` +
        (hasPe ? `, PE ${r.reported_pe} heard` : "") +
        painText(r) +
        romText(r) +
        (r.shield ? `, limit ${r.shield}` : "");
      const ins = r.instructed_reps || 0;
      const got = r.observed_reps || 0;
      el("rect", { x: x0 - bw, y: y(ins), width: bw, height: y(0) - y(ins), class: "bar instructed" + (r.shield ? " shielded" : "") }, g);
      el("rect", { x: x0, y: y(got), width: bw, height: y(0) - y(got), class: "bar achieved" }, g);
      if (hasPe && ins > 0) heard.push([x0, yPe(r.reported_pe)]);
    });
    if (heard.length > 1) {
      el("polyline", { points: heard.map((p) => p.join(",")).join(" "), class: "pe-line" }, svg);
    }
    heard.forEach(([px, py]) => el("circle", { cx: px, cy: py, r: 4, class: "pe-dot" }, svg));
    for (let k = 1; k <= n; k++) {
      if (n > 24 && k % 2 === 0) continue;
      el("text", { x: pad.l + (k - 1) * slot + slot / 2, y: H - 8, class: "axis", "text-anchor": "middle" }, svg).textContent = k;
    }
    el("line", { x1: pad.l, x2: W - pad.r, y1: y(0), y2: y(0), class: "baseline" }, svg);

    const chart = $("chart");
    chart.replaceChildren(svg);
    chart.dataset.sets = String(rows.length);

    const body = document.querySelector("#history-table tbody");
    body.replaceChildren();
    rows.forEach((r) => {
      const tr = document.createElement("tr");
      const pe = r.reported_pe ?? "–";
      [r.set, r.instructed_reps, r.observed_reps, pe, r.shield || ""].forEach((v) => {
        const td = document.createElement("td");
        td.textContent = String(v);
        tr.appendChild(td);
      });
      body.appendChild(tr);
    });
  }

  // -- the connection ----------------------------------------------------------------------

  function connect() {
    if (!token) {
      connection("no token", "bad");
      showError("This page's address has no session token: open the URL that `physio serve` printed (…/#token=…).");
      setState("no-token");
      return;
    }
    const scheme = window.location.protocol === "https:" ? "wss" : "ws";
    const ws = new WebSocket(`${scheme}://${window.location.host}/ws`);
    state.ws = ws;
    connection("connecting", "");
    ws.addEventListener("open", () => {
      ws.send(JSON.stringify({ type: "auth", token }));
      state.lastHeard = Date.now();
      state.reconnectDelay = 250;
      state.failures = 0;
      connection(state.paused ? "paused" : "connected", state.paused ? "paused" : "ok");
      if (document.body.dataset.state === "connecting") setState("connected");
      updateControls();
    });
    ws.addEventListener("message", receive);
    ws.addEventListener("close", (event) => {
      state.ws = null;
      updateControls();
      if (state.ended) return;
      connection("disconnected — retrying", "bad");
      if (event.code === 4401 || event.code === 4409) {
        connection("refused", "bad");
        showError(`The server refused this page (${event.reason || "wrong or missing session token"}).`);
        return;
      }
      state.failures += 1;
      if (state.failures === 3) {
        showError(
          "Cannot reach the session server: is `physio serve` still running, and is this the URL it printed (with its token)?",
        );
      }
      setTimeout(connect, state.reconnectDelay);
      state.reconnectDelay = Math.min(state.reconnectDelay * 2, 5000);
    });
  }

  // The connection's state, from what the server last sent (it sends a heartbeat every few
  // seconds): a page that hears nothing says so instead of looking alive.
  state.watchdog = setInterval(() => {
    if (!state.ws || state.ended || !state.lastHeard) return;
    const quiet = Math.round((Date.now() - state.lastHeard) / 1000);
    if (quiet >= 40) connection(`no word from the server for ${quiet} s`, "bad");
  }, 1000);

  drawHistory();
  updateControls();
  connect();
})();
