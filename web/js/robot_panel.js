// Live-state panel of a robot campaign (backend "robot"), shown on its duel page: the cell's
// phase, why the last push stopped, the tracked pose against the expected start (polled at
// 4 Hz), an Abort button and the operator's "Block reset — confirm" button.
import { get, post, showError } from './api.js';
import { h, clear } from './dom.js';

const POLL_MS = 250;
// Fixed decimals (dom.js fmt gives significant digits).
const fmt = (v, d) => (typeof v === 'number' && Number.isFinite(v) ? v.toFixed(d) : '—');

const PHASE_TEXT = {
  idle: 'idle',
  waiting_for_reset: 'waiting for the block reset',
  running: 'running a push',
  holding: 'holding (stopping)',
  stopped: 'stopped',
};

// onState(s): called with every state read (the duel page says what the campaign waits for).
export function robotPanel(cid, onState = () => {}) {
  const phase = h('span.chip.robot-phase#robot-phase', '…');
  const note = h('p.robot-note#robot-note', { 'aria-live': 'polite' }, '');
  const stop = h('p.robot-stop#robot-stop', { hidden: true });
  const err = h('p.robot-error#robot-error', { hidden: true });
  const pose = h('dl.robot-pose#robot-pose');
  const abortBtn = h('button.btn.danger#robot-abort', { onclick: abort, disabled: true, title: 'stop the robot now (the push is stored as failed)' }, 'Abort');
  const resetBtn = h('button.btn.primary#robot-reset', { onclick: confirmReset, disabled: true, title: 'the block is back at its start pose' }, 'Block reset — confirm');
  const el = h(
    'section.card.robot-panel#robot-panel',
    { 'aria-label': 'robot' },
    h('div.robot-head', h('strong', 'Robot'), phase, h('span.robot-fake#robot-fake', { hidden: true }, 'loopback fakes')),
    note,
    stop,
    err,
    pose,
    h('div.robot-buttons', resetBtn, abortBtn),
  );
  let timer = null;
  let inFlight = false;
  let last = null;
  let stopped = false;

  function row(label, value, id) {
    return [h('dt', label), h('dd', { id }, value)];
  }

  function render(s) {
    last = s;
    onState(s);
    phase.textContent = PHASE_TEXT[s.phase] || s.phase;
    phase.className = 'chip robot-phase ph-' + s.phase;
    el.querySelector('#robot-fake').hidden = !s.fake;
    const mine = s.active;
    note.textContent = s.busy && !mine
      ? `The robot is on a push of campaign #${s.busy_campaign_id}.`
      : s.waiting_for_reset
        ? s.reset_confirmed
          ? 'Reset confirmed: the push starts once the block is seen at its start pose.'
          : 'Put the block back at its start pose, then confirm the reset.'
        : mine && s.phase === 'running'
          ? `Push running: control step ${s.control_step}.`
          : s.busy ? '' : 'No push of this campaign on the robot.';
    stop.hidden = !s.stop_reason;
    stop.textContent = s.stop_reason ? `Last push stopped for safety: ${s.stop_reason}. It is stored as a failed experiment and its duel runs again after a reset.` : '';
    const why = s.last_error || (!s.busy && s.worker_error) || '';
    err.hidden = !why;
    err.textContent = why ? `Not started: ${why}` : '';
    const x = s.state;
    const e = s.expected_start;
    const dist = x ? Math.hypot(x.x - e.x, x.y - e.y) : null;
    clear(
      pose,
      row('block x, y', x ? `${fmt(x.x, 2)}, ${fmt(x.y, 2)} cm` : '—', 'robot-xy'),
      row('θ', x ? `${fmt(x.theta, 3)} rad` : '—', 'robot-theta'),
      row('contact d', x ? `${fmt(x.d, 2)} cm` : '—', 'robot-d'),
      row('from start', dist === null ? '—' : `${fmt(dist, 2)} cm, ${fmt(x.theta - e.theta, 3)} rad`, 'robot-dist'),
      row('tracking', s.tracked === null ? '—' : s.tracked ? `tracked, ${fmt(1000 * s.pose_age_s, 0)} ms old` : 'LOST', 'robot-tracked'),
    );
    abortBtn.disabled = !(mine && ['waiting_for_reset', 'running', 'holding'].includes(s.phase));
    resetBtn.disabled = !(s.waiting_for_reset && !s.reset_confirmed) && !(!s.busy && (s.last_error || s.worker_error));
  }

  async function poll() {
    if (stopped || inFlight) return;
    inFlight = true;
    try {
      render(await get(`/campaigns/${cid}/robot`));
    } catch (e) {
      note.textContent = 'Robot state unavailable: ' + e.message;
    } finally {
      inFlight = false;
      if (!stopped) timer = setTimeout(poll, POLL_MS);
    }
  }

  async function abort() {
    abortBtn.disabled = true;
    try {
      render(await post(`/campaigns/${cid}/robot:abort`));
    } catch (e) {
      showError(e, abort);
    }
  }

  async function confirmReset() {
    resetBtn.disabled = true;
    try {
      render(await post(`/campaigns/${cid}/robot:confirm-reset`));
    } catch (e) {
      showError(e, confirmReset);
      if (last) render(last);
    }
  }

  return {
    el,
    start() {
      stopped = false;
      poll();
    },
    stop() {
      stopped = true;
      clearTimeout(timer);
    },
  };
}
