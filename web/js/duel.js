// Duel view: both pushes side by side on one clock, blind voting (A / B / tie / skip, undo) by
// mouse, touch or keyboard, and the next duel fetched as soon as the server has it (SSE).
import { get, post, del, request, uuid, voteWithRetry, campaignEvents, showError, clearError, ApiError } from './api.js';
import { h, clear, fmt, currentCampaign, campaignRefused, streamBadge } from './dom.js';
import { Clock, TopView, sceneFor } from './player.js';
import { robotPanel } from './robot_panel.js';

const SPEEDS = [0.5, 1, 2, 4];
const REVEAL_KEY = 'prefpush.reveal';
// The vote buttons of a duel just shown stay off this long: a double tap on "B better" voted on
// the next duel too, one nobody had watched.
export const VOTE_ARM_MS = 400;
// duels:next answers at once (preparing / ready): one that hangs is retried, not waited for.
// (window.prefpushNextTimeoutMs: shorter in tests/web, so a test need not wait 20 s.)
const NEXT_TIMEOUT_MS = window.prefpushNextTimeoutMs || 20000;

async function pickCampaign() {
  const id = currentCampaign.get();
  if (id) return id;
  const list = (await get('/campaigns')).campaigns || [];
  const open = list.find((c) => c.status === 'active') || list[0];
  return open ? open.id : null;
}

export async function mount(root, params, session) {
  let cid = Number(params[0]) || null;
  try {
    cid = cid || (await pickCampaign());
  } catch (e) {
    showError(e, () => mount(root, params));
    return;
  }
  if (!cid) {
    clear(root, h('section.card.pad', h('h1', 'No campaign yet'), h('p', 'Create one first: ', h('a', { href: '#/campaigns' }, 'Campaigns'), '.')));
    return;
  }
  currentCampaign.set(cid);

  let campaign = null;
  let scene = null;
  let duel = null; // the duel on screen
  let lastVote = null; // {id, duel, outcome}
  // A vote whose answer never came ({duel, outcome, voteId}): the server may have stored it, so a
  // retry sends the same vote_id (counted once) and a 409 "already voted" is that vote.
  let unconfirmed = null;
  const storedMine = new Map(); // duel id -> this expert's vote on it, from the event stream
  let shownAt = 0; // when the duel on screen was shown
  let armTimer = null;
  let busy = false; // a vote, skip or undo in flight
  let fetching = false;
  let again = false;
  let pushesRun = 0;
  let reveal = localStorage.getItem(REVEAL_KEY) === '1';
  let pollTimer = null;
  let destroyed = false;
  let robot = null; // the live-state panel of a robot campaign

  // --- layout
  const title = h('h1.duel-title', `Campaign #${cid}`);
  const chip = h('span.chip#campaign-status', '…');
  const progress = h('span.progress-text#duel-progress', '');
  const statusLine = h('p.status-line#duel-status', { 'aria-live': 'polite' }, 'Loading…');
  const stream = streamBadge();
  const canvasA = h('canvas#canvas-a', { 'aria-label': 'push A, top view' });
  const canvasB = h('canvas#canvas-b', { 'aria-label': 'push B, top view' });
  const infoA = h('div.info#info-a');
  const infoB = h('div.info#info-b');
  const paneA = h('div.pane.side-a', canvasA, infoA);
  const paneB = h('div.pane.side-b', canvasB, infoB);
  const overlay = h('div.overlay#duel-overlay', { hidden: true }, h('div.spinner'), h('p#overlay-text', 'Preparing the next duel…'));
  const stage = h('div.stage#stage', paneA, paneB, overlay);

  const clock = new Clock();
  const viewA = new TopView(canvasA, 'a');
  const viewB = new TopView(canvasB, 'b');
  clock.views.push(viewA, viewB);

  const playBtn = h('button.btn#play', { title: 'play / pause (Space)', onclick: () => clock.toggle() }, h('span', 'Pause'), h('kbd', 'Space'));
  const scrub = h('input#scrub', { type: 'range', min: 0, max: 1000, value: 0, step: 1, 'aria-label': 'time' });
  scrub.addEventListener('input', () => {
    clock.playing = false;
    clock.seek((scrub.value / 1000) * clock.duration);
  });
  const timeText = h('span.time#time-text', '0.00 / 0.00 s');
  const speedBtns = SPEEDS.map((s) =>
    h('button.btn.seg', { dataset: { speed: s }, onclick: () => setSpeed(s), title: 'speed ([ and ])' }, `${s}×`),
  );
  // phone: one button cycles the speeds
  const speedCycle = h('button.btn.seg.on#speed-cycle', { title: 'speed', onclick: () => setSpeed(SPEEDS[(SPEEDS.indexOf(clock.speed) + 1) % SPEEDS.length]) }, '1×');
  const loopBtn = h('button.btn.seg#loop', { onclick: () => setLoop(!clock.loop), title: 'loop (L)' }, 'Loop ', h('kbd', 'L'));
  const transport = h('div.transport', playBtn, scrub, timeText, h('div.segs', speedBtns), speedCycle, loopBtn);

  const key = (k) => h('kbd', k);
  const btnA = h('button.btn.vote.vote-a#vote-a', { onclick: () => vote('a') }, h('span.big', 'A better'), key('←'));
  const btnTie = h('button.btn.vote.vote-tie#vote-tie', { onclick: () => vote('tie') }, h('span.big', 'Tie'), key('↓'));
  const btnB = h('button.btn.vote.vote-b#vote-b', { onclick: () => vote('b') }, h('span.big', 'B better'), key('→'));
  const btnSkip = h('button.btn.aux#skip', { onclick: skip }, 'Skip ', key('S'));
  const btnUndo = h('button.btn.aux#undo', { onclick: undo, disabled: true }, 'Undo ', key('U'));
  const btnReveal = h('button.btn.aux#reveal', { onclick: () => setReveal(!reveal), 'aria-pressed': String(reveal) }, '', key('P'));
  const voteRow = h('div.votes', btnA, btnTie, btnB);
  const auxRow = h('div.aux-row', btnSkip, btnUndo, btnReveal);
  const lastStrip = h('div.last-vote#last-vote', { hidden: true });

  clear(
    root,
    h(
      'section.duel',
      h('div.duel-head', title, chip, progress, stream.el),
      statusLine,
      h('div#robot-slot'),
      stage,
      transport,
      voteRow,
      auxRow,
      lastStrip,
    ),
  );

  clock.listeners.push(() => {
    playBtn.firstChild.textContent = clock.playing ? 'Pause' : 'Play';
    speedCycle.textContent = `${clock.speed}×`;
    if (document.activeElement !== scrub) scrub.value = clock.duration ? Math.round((clock.t / clock.duration) * 1000) : 0;
    timeText.textContent = `${clock.t.toFixed(2)} / ${clock.duration.toFixed(2)} s`;
    if (duel && clock.startedAt !== null && window.prefpushDuel && window.prefpushDuel.id === duel.id && !window.prefpushDuel.playingAt)
      window.prefpushDuel.playingAt = clock.startedAt;
  });

  function setSpeed(s) {
    clock.speed = s;
    for (const b of speedBtns) b.classList.toggle('on', Number(b.dataset.speed) === s);
  }
  function setLoop(on) {
    clock.loop = on;
    loopBtn.classList.toggle('on', on);
    loopBtn.setAttribute('aria-pressed', String(on));
  }
  function setReveal(on) {
    reveal = on;
    localStorage.setItem(REVEAL_KEY, on ? '1' : '0');
    btnReveal.firstChild.textContent = on ? 'Hide params ' : 'Show params ';
    btnReveal.setAttribute('aria-pressed', String(on));
    renderInfo();
  }
  setSpeed(1);
  setLoop(true);
  setReveal(reveal);

  const setStatus = (text) => (statusLine.textContent = text);
  const setBusyOverlay = (text) => {
    overlay.hidden = !text;
    if (text) overlay.querySelector('#overlay-text').textContent = text;
    stage.classList.toggle('dim', !!text);
  };
  const enableVotes = (on) => {
    for (const b of [btnA, btnTie, btnB, btnSkip]) b.disabled = !on;
  };
  const armed = () => performance.now() - shownAt >= VOTE_ARM_MS;

  function paramsTable(e) {
    if (!e) return h('p.muted', '–');
    const names = campaign && campaign.space ? campaign.space.map((p) => p.name) : Object.keys(e.params || {});
    return h(
      'div.kv-line',
      names.map((k) => h('span', h('b', k), ' ', fmt((e.params || {})[k], 4))),
      h('span.cost', h('b', 'cost'), ' ', fmt(e.cost, 4)),
      h('span', e.status || '–'),
    );
  }
  function renderInfo() {
    for (const [el, side] of [
      [infoA, 'a'],
      [infoB, 'b'],
    ]) {
      if (reveal && duel) clear(el, paramsTable(duel[side]));
      else clear(el);
      el.hidden = !(reveal && duel);
    }
  }

  function showDuel(d) {
    duel = d;
    root.dataset.duelId = String(d.id);
    window.prefpushDuel = { id: d.id, shownAt: performance.now(), playingAt: null };
    const ta = d.a && d.a.trajectory,
      tb = d.b && d.b.trajectory;
    // A push of a backend-none campaign is run by the lab's own runner: until it reports, there
    // is nothing to watch, and the server refuses the vote (a UI probe found the buttons on).
    const unrun = (e) => e && (e.status === 'pending' || e.status === 'running');
    const note = (e, tr) =>
      tr && tr.length ? '' : unrun(e) ? 'waiting for the lab\'s runner to report this push' : e && e.status === 'error' ? 'push failed: ' + (e.error || '') : '';
    viewA.set(scene, ta, tb, note(d.a, ta));
    viewB.set(scene, tb, ta, note(d.b, tb));
    clock.load([ta, tb]);
    title.textContent = `${campaign ? campaign.name : 'Campaign'} · duel ${d.seq ?? d.id}`;
    setBusyOverlay('');
    shownAt = performance.now();
    enableVotes(false);
    clearTimeout(armTimer);
    renderInfo();
    clock.draw();
    if (unrun(d.a) || unrun(d.b)) {
      setStatus("Both pushes are run by the lab's runner; the vote opens once both are reported.");
      // 'experiment-reported' shows the duel again; a slow poll in case the stream is down
      clearTimeout(pollTimer);
      pollTimer = setTimeout(() => duel === d && fetchNext(), 5000);
      return;
    }
    armTimer = setTimeout(() => {
      if (duel === d && !busy) enableVotes(true);
    }, VOTE_ARM_MS);
    const srcText = d.source === 'pool' ? 'recorded pushes' : 'new duel';
    setStatus(`Which push is better? Watch both, then vote (${srcText}).`);
  }

  async function refreshCampaign() {
    try {
      campaign = await get(`/campaigns/${cid}`);
    } catch (e) {
      // Refused on the first load (#/duel/999, or not open to this expert): the page says so and
      // stops, instead of an empty duel whose stream reconnected for good (a UI probe).
      if (!campaign && (e.status === 404 || e.status === 403)) {
        teardown();
        campaignRefused(root, cid, e);
        return;
      }
      if (e.status === 404) {
        setStatus(e.message);
        return;
      }
      throw e;
    }
    chip.textContent = campaign.status;
    chip.className = 'chip st-' + campaign.status;
    const p = campaign.progress || {};
    const pushes = p.experiments_executed ?? 0;
    progress.textContent = `${p.primary_votes ?? 0} / ${campaign.budget} votes · ${pushes} push${pushes === 1 ? '' : 'es'}`;
    if (!duel) title.textContent = campaign.name;
  }

  // Fetches the caller's next duel; while the server prepares it, says what it is doing and
  // waits for the duel-ready event (with a slow poll as a safety net).
  async function fetchNext() {
    if (!loaded) return; // loadScene() fetches once the campaign and its scene are there
    if (fetching) {
      again = true;
      return;
    }
    fetching = true;
    clearTimeout(pollTimer);
    try {
      do {
        again = false;
        const sentAt = performance.now();
        const r = await request('POST', `/campaigns/${cid}/duels:next`, undefined, { signal: AbortSignal.timeout(NEXT_TIMEOUT_MS) });
        if (destroyed) return;
        if (window.prefpushTimings) Object.assign(window.prefpushTimings, { nextSent: sentAt, nextGot: performance.now() });
        const st = r.data.status;
        if (st === 'ready' && r.data.duel) {
          showDuel(r.data.duel);
        } else {
          duel = null;
          enableVotes(false);
          renderInfo();
          const text =
            st === 'completed'
              ? 'This campaign is completed: the budget is spent. See the Model view for the result.'
              : st === 'paused'
                ? 'This campaign is paused. Resume it in Campaigns to vote.'
                : st === 'closed'
                  ? 'This campaign is closed.'
                  : st === 'waiting'
                    ? 'Waiting: the remaining duels are held by other experts.'
                    : 'The server is preparing the next duel…';
          setStatus(text);
          setBusyOverlay(st === 'preparing' || st === 'waiting' ? text : '');
          if (st === 'completed' || st === 'paused' || st === 'closed') {
            viewA.set(scene, null, null, st);
            viewB.set(scene, null, null, st);
            clock.load([]);
            clock.draw();
          }
          if (st === 'preparing' || st === 'waiting') pollTimer = setTimeout(fetchNext, 5000);
        }
      } while (again);
      clearError();
    } catch (e) {
      if (!destroyed) {
        setBusyOverlay('');
        showError(e, fetchNext);
        setStatus('Could not get the next duel: ' + e.message);
      }
    } finally {
      fetching = false;
    }
  }

  // The server has this expert's vote on `voted` (its answer was lost, the event stream said so):
  // the page carries on as if the answer had come.
  function acceptStored(voted, row) {
    unconfirmed = null;
    lastVote = { id: row.id, duel: voted, outcome: row.outcome };
    if (duel && duel.id === voted.id) duel = null;
    enableVotes(false);
    btnUndo.disabled = false;
    clearError();
    renderLast();
    const label = row.outcome === 'tie' ? 'tie' : `${String(row.outcome).toUpperCase()} better`;
    setStatus(`Recorded: ${label} (its answer had been lost). Getting the next duel…`);
    fetchNext();
  }

  async function vote(outcome) {
    if (!duel || busy || !armed()) return;
    busy = true;
    enableVotes(false);
    btnUndo.disabled = true; // an undo now would take back the previous vote, not this one
    const voted = duel;
    const resend = unconfirmed && unconfirmed.duel.id === voted.id && unconfirmed.outcome === outcome;
    const voteId = resend ? unconfirmed.voteId : uuid();
    window.prefpushTimings = { click: performance.now() }; // read by tests/web/bench_load.mjs
    clock.playing = false; // the voted duel stops; its frames would only compete with the next one
    const labelOf = (o) => (o === 'tie' ? 'tie' : `${o.toUpperCase()} better`);
    let label = labelOf(outcome);
    const btn = { a: btnA, b: btnB, tie: btnTie }[outcome];
    btn.classList.add('chosen');
    setStatus(`Voted: ${label}. Sending…`);
    const onRetry = (n, e) => setStatus(`Voted: ${label}. Answer lost (${e.message}); retry ${n} with the same vote id…`);
    try {
      let r;
      try {
        r = await voteWithRetry(voted.id, outcome, voteId, onRetry);
      } catch (e) {
        // The server's 409 for a second vote of the same expert on a duel ("you already voted").
        if (!(e instanceof ApiError && e.status === 409 && /already voted/.test(e.message))) throw e;
        if (unconfirmed && unconfirmed.duel.id === voted.id) {
          // The earlier vote whose answer was lost is stored: fetch it by its own vote_id.
          outcome = unconfirmed.outcome;
          label = labelOf(outcome);
          r = await voteWithRetry(voted.id, outcome, unconfirmed.voteId, onRetry);
        } else {
          // Voted in another tab or window: this duel is done here too.
          unconfirmed = null;
          if (duel === voted) duel = null;
          setStatus(`${e.message}. Getting the next duel…`);
          clearError();
          busy = false;
          btnUndo.disabled = !lastVote;
          await fetchNext();
          return;
        }
      }
      unconfirmed = null;
      window.prefpushTimings.acked = performance.now();
      lastVote = { id: r.data.id, duel: voted, outcome };
      // The voted duel is done: no second vote on it, but undo works while the next one loads.
      if (duel === voted) duel = null;
      busy = false;
      btnUndo.disabled = false;
      clearError();
      setStatus(`Recorded: ${label}. Getting the next duel…`);
      renderLast();
      // The overlay only when the next duel takes a while: repainting the dimmed panes would
      // compete with a next duel that is already prepared.
      const slow = setTimeout(() => !duel && setBusyOverlay('Preparing the next duel…'), 250);
      await fetchNext();
      clearTimeout(slow);
      refreshCampaign().catch(() => {});
    } catch (e) {
      const unknown = e instanceof ApiError && (e.status === 0 || e.status >= 500);
      if (unknown && storedMine.has(voted.id)) {
        busy = false;
        acceptStored(voted, storedMine.get(voted.id));
        return;
      }
      if (unknown) unconfirmed = { duel: voted, outcome, voteId };
      btnUndo.disabled = !lastVote;
      if (duel === voted && e.status === 409) {
        // Refused for the campaign's state (paused or closed meanwhile): the next-duel answer
        // says which, and the buttons stay off instead of repeating the 409 on every tap.
        duel = null;
        fetchNext();
      } else if (duel === voted) {
        enableVotes(true);
        clock.playing = true;
      }
      setStatus(
        unknown
          ? `Vote not confirmed: ${e.message}. Retry sends the same vote; the server counts it once.`
          : `Vote not recorded: ${e.message}`,
      );
      showError(e, () => vote(outcome));
    } finally {
      setTimeout(() => btn.classList.remove('chosen'), 350);
      busy = false;
    }
  }

  function renderLast() {
    if (!lastVote) {
      lastStrip.hidden = true;
      return;
    }
    const d = lastVote.duel;
    const o = lastVote.outcome;
    const side = (s) =>
      h(
        `div.lv-side.side-${s}${o === s ? '.won' : ''}`,
        h('b', s.toUpperCase()),
        ` cost ${fmt(d[s] && d[s].cost, 4)} · `,
        ((campaign && campaign.space) || Object.keys((d[s] && d[s].params) || {}).map((name) => ({ name })))
          .map((p) => `${p.name} ${fmt(d[s] && d[s].params ? d[s].params[p.name] : null, 3)}`)
          .join(', '),
      );
    clear(lastStrip, h('div.lv-head', `Your last vote (duel ${d.seq ?? d.id}): `, h('b', o === 'tie' ? 'tie' : `${o.toUpperCase()} better`)), side('a'), side('b'));
    lastStrip.hidden = false;
  }

  let undoing = false;
  async function undo() {
    if (!lastVote || undoing || busy) return;
    undoing = true;
    try {
      await del(`/votes/${lastVote.id}`);
      setStatus(`Vote on duel ${lastVote.duel.seq ?? lastVote.duel.id} undone.`);
      lastVote = null;
      btnUndo.disabled = true;
      renderLast();
      clearError();
      await fetchNext();
      refreshCampaign().catch(() => {});
    } catch (e) {
      showError(e, undo);
    } finally {
      undoing = false;
    }
  }

  async function skip() {
    if (!duel || busy || !armed()) return;
    if (unconfirmed && unconfirmed.duel.id === duel.id) return vote(unconfirmed.outcome); // it may be stored
    busy = true;
    enableVotes(false);
    try {
      await post(`/duels/${duel.id}:skip`);
      setStatus('Duel skipped (not a vote). Getting another one…');
      clearError();
      await fetchNext();
    } catch (e) {
      enableVotes(true);
      setStatus('Skip failed: ' + e.message);
      showError(e, skip);
    } finally {
      busy = false;
    }
  }

  const onKey = (ev) => {
    // A held key repeats: no second vote, skip or undo from one press. A view replaced by a newer
    // route takes no keys even before its cleanup has run.
    if (ev.repeat || !root.isConnected) return;
    if (ev.target.closest && ev.target.closest('input, textarea, select')) return;
    if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
    const k = ev.key;
    const act = {
      ArrowLeft: () => vote('a'),
      ArrowRight: () => vote('b'),
      ArrowDown: () => vote('tie'),
      s: skip,
      S: skip,
      u: undo,
      U: undo,
      ' ': () => clock.toggle(),
      l: () => setLoop(!clock.loop),
      L: () => setLoop(!clock.loop),
      p: () => setReveal(!reveal),
      P: () => setReveal(!reveal),
      '[': () => setSpeed(SPEEDS[Math.max(0, SPEEDS.indexOf(clock.speed) - 1)]),
      ']': () => setSpeed(SPEEDS[Math.min(SPEEDS.length - 1, SPEEDS.indexOf(clock.speed) + 1)]),
    }[k];
    if (act) {
      ev.preventDefault();
      act();
    }
  };
  document.addEventListener('keydown', onKey);
  const onResize = () => clock.draw();
  window.addEventListener('resize', onResize);

  const events = campaignEvents(
    cid,
    {
      'duel-ready': () => {
        if (!duel && !busy) fetchNext();
      },
      progress: (d) => {
        if (duel) return;
        if (d.stage === 'push') pushesRun += 1;
        else pushesRun = 0;
        const where = campaign && campaign.backend === 'robot' ? 'the robot' : 'the simulator';
        const text = d.stage === 'push' ? `Running push ${pushesRun} of up to 2 on ${where}…` : `Fitting the model and choosing the next duel (${d.votes ?? 0} votes)…`;
        setStatus(text);
        setBusyOverlay(text);
      },
      'vote-recorded': (d) => {
        refreshCampaign().catch(() => {});
        const mine = d && session && session.me && d.expert_id === session.me.id;
        if (mine && d.kind === 'vote') storedMine.set(d.duel_id, d);
        if (mine && !busy && unconfirmed && d.duel_id === unconfirmed.duel.id) {
          acceptStored(unconfirmed.duel, d); // the vote whose answer was lost is stored
          return;
        }
        // The duel on screen voted by this expert elsewhere (another tab): move on.
        if (mine && duel && d.duel_id === duel.id && !busy) {
          duel = null;
          enableVotes(false);
          setStatus('This duel was voted in another tab or window. Getting the next duel…');
          fetchNext();
        }
      },
      'vote-undone': (d) => {
        if (d) storedMine.delete(d.duel_id);
        refreshCampaign().catch(() => {});
      },
      'vote-restored': () => refreshCampaign().catch(() => {}),
      'campaign-status': (d) => {
        refreshCampaign().catch(() => {});
        if (d && d.status === 'active' && !duel) fetchNext();
        if (d && d.status !== 'active' && duel) fetchNext();
      },
      error: (d) => {
        if (d && d.message) setStatus('Server: ' + d.message);
      },
      'experiment-reported': (d) => {
        if (duel && d && (d.experiment_id === duel.a.id || d.experiment_id === duel.b.id)) fetchNext();
      },
      'experiment-failed': (d) => {
        pushesRun = 0;
        if (d && d.message && !duel) {
          setStatus(d.message);
          setBusyOverlay(d.message);
        }
      },
    },
    (s) => {
      stream.set(s);
      if (s === 'open' && !duel && !busy) fetchNext();
    },
  );

  // The campaign and its scene (goal, tolerance, workspace) before any duel: a duel drawn without
  // them hid the goal from the expert. A failure is retried every 3 s and stays on the banner.
  let sceneTimer = null;
  let loaded = false;
  async function loadScene() {
    clearTimeout(sceneTimer);
    try {
      await refreshCampaign();
      if (!campaign || destroyed) return; // no such campaign: refreshCampaign said so
      scene = await sceneFor(campaign.backend);
      if (destroyed) return;
      loaded = true;
      clearError();
      if (campaign.backend === 'robot' && !robot) {
        const waitText = 'Waiting for the block reset: put the block at its start pose, then press "Block reset — confirm".';
        robot = robotPanel(cid, (st) => {
          if (!duel && st.waiting_for_reset && !st.reset_confirmed && statusLine.textContent !== waitText) {
            setStatus(waitText);
            setBusyOverlay(waitText);
          }
        });
        root.querySelector('#robot-slot').replaceWith(robot.el);
        robot.start();
      }
      await fetchNext();
    } catch (e) {
      if (destroyed) return;
      showError(e, loadScene);
      setStatus(`Could not load the campaign: ${e.message}. Trying again…`);
      sceneTimer = setTimeout(loadScene, 3000);
    }
  }
  const teardown = () => {
    destroyed = true;
    clearTimeout(pollTimer);
    clearTimeout(armTimer);
    clearTimeout(sceneTimer);
    if (robot) robot.stop();
    events.close();
    clock.stop();
    document.removeEventListener('keydown', onKey);
    window.removeEventListener('resize', onResize);
  };
  await loadScene();
  return teardown;
}
