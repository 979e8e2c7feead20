// lasyn study: the participant's page. Draws every step of the study from the server's STATE
// (see src/study/README.md, "The protocol between page and server"). Plain DOM, no framework; all text goes in via textContent.
(function () {
  'use strict';

  const TOKEN_RE = /^[0-9a-f]{32}$/;
  const RETRY_DELAYS_MS = [500, 1000, 2000, 4000]; // network failures: ~7.5 s of retries, then an error
  const REDIRECT_DELAY_MS = 3000;
  const SEEK_TOLERANCE_S = 1.5; // timeupdate may lag playback a little; a bigger jump is a seek

  const appEl = document.getElementById('app');
  const messageEl = document.getElementById('message');
  const query = new URLSearchParams(location.search);

  let token = TOKEN_RE.test(query.get('t') || '') ? query.get('t') : '';
  let design = null;
  let pageKey = '';       // what is on screen; an unchanged state does not redraw it (the video keeps playing)
  let videoPage = null;   // controller of the video page while it is shown
  let prefetched = null;  // {url, video}: the next stimulus, already loading
  let busy = false;       // a submission is in flight

  // ---------- DOM helpers ----------

  // el('p', {class: 'x', text: 'hi'}, [children]): attributes are set as attributes, text as textContent.
  function el(tag, attrs, children) {
    const node = document.createElement(tag);
    for (const [key, value] of Object.entries(attrs || {})) {
      if (value === false || value === null || value === undefined) continue;
      if (key === 'text') node.textContent = String(value);
      else node.setAttribute(key, value === true ? '' : String(value));
    }
    for (const child of children || []) if (child) node.appendChild(child);
    return node;
  }

  // Plain text with blank lines between paragraphs; single newlines are kept by CSS (white-space: pre-line).
  function paragraphs(text) {
    const box = el('div', { class: 'text' });
    String(text || '').split(/\n[ \t]*\n/).map((p) => p.trim()).filter(Boolean)
      .forEach((p) => box.appendChild(el('p', { text: p })));
    return box;
  }

  function actions(...buttons) {
    return el('div', { class: 'actions' }, buttons);
  }

  function studyTitle() {
    return design && design.title ? el('p', { class: 'study-title', text: design.title }) : null;
  }

  function showMessage(text, kind) {
    messageEl.textContent = text;
    messageEl.className = kind || 'error';
  }

  function clearMessage() {
    messageEl.textContent = '';
    messageEl.className = '';
  }

  // Replaces the page with a new <main data-step>; stops the old video so it cannot play on unseen.
  function mount(step, children) {
    if (videoPage) videoPage.destroy();
    videoPage = null;
    const main = el('main', { 'data-step': step }, children);
    appEl.textContent = '';
    appEl.appendChild(main);
    window.scrollTo(0, 0);
    // Move focus to the new heading so keyboard and screen-reader users start at the top of the page.
    const heading = main.querySelector('h1');
    if (heading) {
      heading.tabIndex = -1;
      heading.focus({ preventScroll: true });
    }
    return main;
  }

  // ---------- token and server calls ----------

  // Keeps the token in the URL (other query parameters untouched) so a reopened tab resumes.
  function setToken(value) {
    token = value || '';
    const url = new URL(location.href);
    if (token) url.searchParams.set('t', token);
    else url.searchParams.delete('t');
    history.replaceState(history.state, '', url.pathname + url.search + url.hash);
  }

  function withToken(url) {
    if (!token) return url; // the cookie still authorises the request
    return url + (url.indexOf('?') >= 0 ? '&' : '?') + 't=' + encodeURIComponent(token);
  }

  class ApiError extends Error {
    constructor(message, status, retried) {
      super(message);
      this.status = status;   // 0: no connection
      this.retried = retried; // the request was sent more than once
    }
  }

  const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

  // GET when body is undefined, else POST JSON. Retries dropped connections (and gateway errors) so an
  // answer is not lost to a flaky network; the server treats repeated submissions as idempotent.
  async function api(path, body) {
    const options = { method: body === undefined ? 'GET' : 'POST', headers: {}, cache: 'no-store', credentials: 'same-origin' };
    if (token) options.headers['X-Lasyn-Token'] = token;
    if (body !== undefined) {
      options.headers['Content-Type'] = 'application/json';
      options.body = JSON.stringify(body);
    }
    for (let attempt = 0; ; attempt++) {
      const canRetry = attempt < RETRY_DELAYS_MS.length;
      let response;
      try {
        response = await fetch(path, options);
      } catch (err) {
        if (canRetry) { await sleep(RETRY_DELAYS_MS[attempt]); continue; }
        throw new ApiError('No connection to the server. Please check your internet connection and try again.', 0, true);
      }
      if (response.status >= 502 && response.status <= 504 && canRetry) { await sleep(RETRY_DELAYS_MS[attempt]); continue; }
      const data = await response.json().catch(() => null);
      if (response.ok && data) return data;
      const text = data && typeof data.error === 'string' && data.error ? data.error : 'The server answered with error ' + response.status + '.';
      throw new ApiError(text, response.status, attempt > 0);
    }
  }

  async function handleError(err) {
    if (err.status === 401) {
      // The token is unknown (or expired): start over from the consent page.
      setToken('');
      showConsent();
      showMessage('Your session could not be found. Please give your consent again to continue.');
      return;
    }
    showMessage(err.message || String(err));
    // A retried POST may have reached the server the first time; a 409 then only means it moved on.
    if (err.status === 409 && err.retried) {
      const before = pageKey;
      try { applyState((await api('/api/state')).state); } catch (e) { /* keep the first message */ }
      if (pageKey !== before) clearMessage();
    }
  }

  // Runs one submission for a button: no double submission, then follows the state the server returns.
  // restore() re-enables the button afterwards (default: plain enable).
  async function act(button, call, restore) {
    if (busy) return;
    busy = true;
    button.disabled = true;
    button.setAttribute('aria-busy', 'true');
    try {
      const data = await call();
      clearMessage();
      if (data.token) setToken(data.token);
      applyState(data.state);
    } catch (err) {
      await handleError(err);
    } finally {
      busy = false;
      button.removeAttribute('aria-busy');
      if (restore) restore(); else button.disabled = false;
    }
  }

  // ---------- following the state ----------

  function stateKey(state) {
    if (state.step !== 'video' || !state.video) return state.step;
    return ['video', state.practice ? 'practice' : 'test', state.position, state.video.id].join(':');
  }

  function applyState(state) {
    if (!state || typeof state.step !== 'string') { showMessage('Unexpected answer from the server.'); return; }
    const key = stateKey(state);
    if (key === pageKey) {
      if (videoPage) videoPage.update(state);
      return;
    }
    pageKey = key;
    switch (state.step) {
      case 'pre_questionnaire': showQuestionnaire('pre'); break;
      case 'instructions': showInstructions(); break;
      case 'video': showVideo(state); break;
      case 'post_questionnaire': showQuestionnaire('post'); break;
      case 'done': showDone(state); break;
      default: showMessage('Unknown study step "' + state.step + '". Please reload the page.');
    }
  }

  // ---------- consent and instructions ----------

  function startBody() {
    const body = { consent: true, screen: { width: window.screen.width, height: window.screen.height } };
    const ids = { prolific_pid: 'PROLIFIC_PID', study_id: 'STUDY_ID', session_id: 'SESSION_ID' };
    for (const [field, param] of Object.entries(ids)) if (query.get(param)) body[field] = query.get(param);
    return body;
  }

  function showConsent() {
    pageKey = 'consent';
    const agree = el('button', { type: 'button', id: 'consent-agree', class: 'primary', text: 'I agree' });
    agree.addEventListener('click', () => act(agree, () => api('/api/start', startBody())));
    mount('consent', [studyTitle(), el('h1', { text: 'Consent' }), paragraphs(design.consent),
      el('p', { class: 'hint', text: 'If you do not agree, simply close this page.' }), actions(agree)]);
  }

  function showInstructions() {
    const start = el('button', { type: 'button', id: 'instructions-start', class: 'primary', text: 'Start' });
    start.addEventListener('click', () => act(start, () => api('/api/instructions', {})));
    mount('instructions', [studyTitle(), el('h1', { text: 'Instructions' }), paragraphs(design.instructions), actions(start)]);
  }

  // ---------- questionnaires ----------

  function fieldLabel(field) {
    return [document.createTextNode(field.label + ' '),
      field.required ? null : el('span', { class: 'optional', text: '(optional)' })];
  }

  // Each builder returns {node, focusable, read()}; read() gives {value} | {empty: true} | {error}.
  function integerField(field) {
    const id = 'f-' + field.id;
    const input = el('input', { type: 'number', id, name: field.id, min: field.min, max: field.max, step: 1,
      inputmode: 'numeric', required: Boolean(field.required) });
    const node = el('div', { class: 'field' }, [el('label', { for: id }, fieldLabel(field)), input]);
    const read = () => {
      const raw = input.value.trim();
      if (raw === '') return input.validity.badInput ? { error: field.label + ': please enter a number.' } : { empty: true };
      const n = Number(raw);
      const low = typeof field.min === 'number' ? field.min : -Infinity;
      const high = typeof field.max === 'number' ? field.max : Infinity;
      if (Number.isInteger(n) && n >= low && n <= high) return { value: n };
      const range = isFinite(low) && isFinite(high) ? ' from ' + low + ' to ' + high : '';
      return { error: field.label + ': please enter a whole number' + range + '.' };
    };
    return { node, focusable: input, read };
  }

  function choiceField(field) {
    const radios = (field.options || []).map((option, i) =>
      el('input', { type: 'radio', id: 'f-' + field.id + '-' + i, name: field.id, value: option, required: Boolean(field.required) }));
    const choices = el('div', { class: 'choices' }, radios.map((radio, i) =>
      el('label', { for: radio.id, class: 'choice' }, [radio, el('span', { text: field.options[i] })])));
    const node = el('fieldset', { class: 'field' }, [el('legend', {}, fieldLabel(field)), choices]);
    const read = () => {
      const checked = radios.find((r) => r.checked);
      return checked ? { value: checked.value } : { empty: true };
    };
    return { node, focusable: radios[0], read };
  }

  function textField(field) {
    const id = 'f-' + field.id;
    const area = el('textarea', { id, name: field.id, rows: 4, maxlength: field.max_length > 0 ? field.max_length : null,
      required: Boolean(field.required) });
    const node = el('div', { class: 'field' }, [el('label', { for: id }, fieldLabel(field)), area]);
    const read = () => (area.value.trim() === '' ? { empty: true } : { value: area.value.trim() });
    return { node, focusable: area, read };
  }

  const FIELD_BUILDERS = { integer: integerField, choice: choiceField, text: textField };

  function showQuestionnaire(which) {
    const fields = (which === 'pre' ? design.pre_questionnaire : design.post_questionnaire) || [];
    const controls = fields.map((field) => Object.assign({ field }, (FIELD_BUILDERS[field.type] || textField)(field)));
    const submit = el('button', { type: 'submit', id: 'questionnaire-submit', class: 'primary', text: 'Continue' });
    // noValidate: our own check shows one clear message instead of the browser's bubbles.
    const form = el('form', { id: 'questionnaire-form', novalidate: true },
      controls.map((c) => c.node).concat([actions(submit)]));

    form.addEventListener('submit', (event) => {
      event.preventDefault();
      if (busy) return;
      const answers = {};
      const problems = [];   // wrong values, each named: the participant must fix them
      const unanswered = []; // required fields left empty: marked in red, only counted below
      let firstBad = null;
      for (const c of controls) {
        const result = c.read();
        const missing = !result.error && result.empty && c.field.required;
        if (result.error) problems.push(result.error);
        if (missing) unanswered.push(c.field);
        const bad = Boolean(result.error) || missing;
        c.node.classList.toggle('invalid', bad);
        if (c.focusable) c.focusable.setAttribute('aria-invalid', bad ? 'true' : 'false');
        if (bad) firstBad = firstBad || c.focusable;
        else if (!result.empty) answers[c.field.id] = result.value; // optional and empty: omitted
      }
      // One short message: the message area sticks to the bottom of the screen, and a sentence per
      // unanswered question covered half of a phone's screen, over the very questions it named.
      if (unanswered.length === 1) problems.push(unanswered[0].label + ': please answer this question.');
      else if (unanswered.length > 1) problems.push('Please answer the ' + unanswered.length + ' questions marked in red.');
      if (problems.length) {
        showMessage(problems.join(' '));
        if (firstBad) firstBad.focus();
        return;
      }
      act(submit, () => api('/api/questionnaire', { which, answers }));
    });

    const heading = which === 'pre' ? 'Before you start' : 'A few last questions';
    mount(which + '_questionnaire', [studyTitle(), el('h1', { text: heading }), form]);
  }

  // ---------- video page ----------

  // Starts loading the next stimulus in a hidden, muted element outside #app so it survives the page change.
  function prefetch(next) {
    if (!next || !next.url || (prefetched && prefetched.url === next.url)) return;
    discardPrefetch();
    const video = el('video', { preload: 'auto', muted: true, playsinline: true, class: 'hidden', 'aria-hidden': 'true', tabindex: -1 });
    video.muted = true;
    video.src = withToken(next.url);
    document.body.appendChild(video);
    prefetched = { url: next.url, video };
  }

  function discardPrefetch() {
    if (!prefetched) return;
    prefetched.video.removeAttribute('src');
    prefetched.video.load(); // aborts the download
    prefetched.video.remove();
    prefetched = null;
  }

  // The prefetched element itself becomes the stimulus: its buffered data comes along with it.
  function takePrefetched(url) {
    if (!prefetched || prefetched.url !== url) { discardPrefetch(); return null; }
    const video = prefetched.video;
    prefetched = null;
    video.removeAttribute('class');
    video.removeAttribute('aria-hidden');
    video.removeAttribute('tabindex');
    video.removeAttribute('muted');
    video.muted = false;
    return video;
  }

  function scaleGroup(question) {
    const labels = question.labels || [];
    const min = typeof question.min === 'number' ? question.min : 0;
    const max = typeof question.max === 'number' ? question.max : labels.length - 1;
    const radios = [];
    const points = el('div', { class: 'scale-points' });
    for (let score = min; score <= max; score++) {
      const radio = el('input', { type: 'radio', id: 'q-' + question.id + '-' + score, name: question.id, value: score });
      const label = labels[score - min] ? score + ' \u2014 ' + labels[score - min] : String(score);
      points.appendChild(el('label', { for: radio.id, class: 'choice point' }, [radio, el('span', { text: label })]));
      radios.push(radio);
    }
    const node = el('fieldset', { class: 'scale' }, [el('legend', { text: question.text }), points]);
    return { id: question.id, node, radios };
  }

  function showVideo(state) {
    const current = state.video;
    let ended = Boolean(current.ended);                      // watched to the end, here or before a reload
    let endedSent = ended ? Promise.resolve() : null;        // the "ended" POST (null: not sent or failed)
    let furthest = 0;                                        // furthest time played
    let gone = false;                                        // the page was replaced; ignore late events

    const video = takePrefetched(current.url) || el('video', { preload: 'auto' });
    video.id = 'stimulus';
    video.className = 'stimulus';
    video.removeAttribute('controls');
    video.playsInline = true;
    video.setAttribute('playsinline', '');
    video.setAttribute('disablepictureinpicture', '');
    video.setAttribute('disableremoteplayback', '');
    video.setAttribute('controlslist', 'nodownload noplaybackrate noremoteplayback');
    if (!video.getAttribute('src')) video.src = withToken(current.url);

    const play = el('button', { type: 'button', id: 'play', class: 'primary' });
    const groups = (design.questions || []).map(scaleGroup);
    const next = el('button', { type: 'submit', id: 'rating-submit', class: 'primary', text: 'Next', disabled: true });
    const hint = el('p', { class: 'hint', text: 'You can rate the video once it has played to the end.' });
    const form = el('form', { id: 'rating-form', class: 'rating', novalidate: true },
      [hint].concat(groups.map((g) => g.node), [actions(next)]));

    const allAnswered = () => groups.every((g) => g.radios.some((r) => r.checked));
    const updateNext = () => { next.disabled = busy || !ended || !allAnswered(); };
    const updatePlay = () => {
      play.textContent = !video.paused && !video.ended ? 'Pause' : ended ? 'Play again' : video.currentTime > 0 ? 'Resume' : 'Play';
    };
    const setLocked = (locked) => {
      // Each radio too, not only its fieldset: input.disabled does not reflect an inherited disabled.
      groups.forEach((g) => { g.node.disabled = locked; g.radios.forEach((r) => { r.disabled = locked; }); });
      form.classList.toggle('locked', locked);
      form.setAttribute('aria-disabled', String(locked));
      hint.classList.toggle('hidden', !locked);
      updateNext();
    };
    const sendEvent = (event) => api('/api/event', { video: current.id, event });
    const sendEnded = () => {
      if (!endedSent) endedSent = sendEvent('ended').catch((err) => { endedSent = null; throw err; });
      return endedSent;
    };
    // Undo any jump beyond what has been played; until the end, the video is watched straight through.
    const guardSeek = () => {
      if (!ended && video.currentTime > furthest + SEEK_TOLERANCE_S) video.currentTime = furthest;
    };

    play.addEventListener('click', () => {
      if (!video.paused && !video.ended) { video.pause(); return; }
      if (video.error) video.load(); // a failed load gets another chance
      video.play().catch((err) => {
        if (err.name !== 'AbortError') showMessage('The video could not be played (' + err.name + '). Please try again.');
      });
    });
    video.addEventListener('contextmenu', (event) => event.preventDefault());
    video.addEventListener('seeking', guardSeek);
    video.addEventListener('timeupdate', () => {
      if (video.seeking) return;
      guardSeek();
      furthest = Math.max(furthest, video.currentTime);
    });
    video.addEventListener('ratechange', () => { if (video.playbackRate !== 1) video.playbackRate = 1; });
    video.addEventListener('play', () => {
      updatePlay();
      sendEvent('play').then((data) => applyState(data.state), handleError);
    });
    video.addEventListener('playing', updatePlay);
    video.addEventListener('pause', updatePlay);
    video.addEventListener('ended', () => {
      ended = true;
      updatePlay();
      setLocked(false);
      sendEnded().then((data) => { if (data) applyState(data.state); }, handleError);
    });
    video.addEventListener('error', () => gone || showMessage('The video could not be loaded. Please press Play to try again.'));
    form.addEventListener('change', updateNext);
    form.addEventListener('submit', (event) => {
      event.preventDefault();
      if (next.disabled) return;
      const scores = {};
      groups.forEach((g) => { scores[g.id] = Number(g.radios.find((r) => r.checked).value); });
      // The server refuses a rating before it has the "ended" event, so (re)send it first if it failed.
      act(next, () => sendEnded().then(() => api('/api/rating', { video: current.id, scores })), updateNext);
    });

    const label = (state.practice ? 'Practice video ' : 'Video ') + state.position + ' of ' + state.total;
    mount('video', [studyTitle(), el('h1', { id: 'progress', class: 'progress', text: label }),
      state.practice ? el('p', { class: 'hint', text: 'This is a practice video to get used to the task.' }) : null,
      el('div', { class: 'player' }, [video, actions(play)]), form]);
    updatePlay();
    setLocked(!ended);
    prefetch(state.next);

    videoPage = {
      update(newState) { prefetch(newState.next); },
      destroy() {
        gone = true;
        video.pause();
        video.removeAttribute('src');
        video.load();
      },
    };
  }

  // ---------- done ----------

  // Only http(s) redirects are followed: a javascript: URL from a bad design file must not run.
  function safeUrl(value) {
    if (!value) return '';
    try {
      const url = new URL(value, location.href);
      return url.protocol === 'https:' || url.protocol === 'http:' ? url.href : '';
    } catch (err) {
      return '';
    }
  }

  function showDone(state) {
    discardPrefetch();
    const completion = state.completion || {};
    const children = [studyTitle(), el('h1', { text: 'Thank you' }), el('p', { text: 'You have completed the study.' })];
    if (completion.code) children.push(el('p', { text: 'Your completion code:' }));
    children.push(el('p', { id: 'completion-code', class: completion.code ? 'code' : 'code hidden', text: completion.code || '' }));
    const redirect = safeUrl(completion.redirect);
    if (redirect) {
      children.push(el('p', {}, [document.createTextNode('You will be taken back automatically in a few seconds. If not, '),
        el('a', { href: redirect, id: 'redirect-link', text: 'continue here' }), document.createTextNode('.')]));
      setTimeout(() => location.assign(redirect), REDIRECT_DELAY_MS);
    }
    mount('done', children);
  }

  // ---------- start ----------

  async function start() {
    try {
      design = await api('/api/design');
    } catch (err) {
      showMessage('The study could not be loaded: ' + err.message + ' Please reload the page.');
      return;
    }
    if (design.title) document.title = design.title;
    setToken(token); // drops a malformed ?t= from the URL
    if (!token) { showConsent(); return; }
    try {
      applyState((await api('/api/state')).state);
    } catch (err) {
      await handleError(err); // 401: back to consent
    }
  }

  start();
})();
