// trackpilot station page: polls /api/state, draws the bed map and the error chart, sends the
// mission commands. No external scripts (the station may have no network).
'use strict';

const $ = (id) => document.getElementById(id);
const DEG = 180 / Math.PI;
let pollMs = 200;
let staleS = 3;

function fmt(v, digits) {
  return v === null || v === undefined || !isFinite(v) ? '-' : Number(v).toFixed(digits);
}

function setText(id, text) {
  const e = $(id);
  if (e.textContent !== text) e.textContent = text;
}

// --- map ----------------------------------------------------------------------------------
// The world frame (x along the bed, y across, y up) mapped onto the canvas at one scale.
function viewOf(state, canvas) {
  const wps = state.mission ? state.mission.waypoints : [];
  let x0, y0, x1, y1;
  if (state.bed && state.bed.length_m) {
    x0 = 0; y0 = 0; x1 = state.bed.length_m; y1 = state.bed.width_m;
  } else if (wps.length) {
    x0 = Math.min(...wps.map((w) => w[0])) - 0.5; x1 = Math.max(...wps.map((w) => w[0])) + 0.5;
    y0 = Math.min(...wps.map((w) => w[1])) - 0.5; y1 = Math.max(...wps.map((w) => w[1])) + 0.5;
  } else {
    x0 = 0; y0 = 0; x1 = 6; y1 = 3.7;
  }
  const bed = [x0, y0, x1, y1];
  // Keep the path and the vehicle in view even when they leave the bed.
  const pts = wps.map((w) => [w[0], w[1]]);
  if (state.nav && isFinite(state.nav.x_m)) pts.push([state.nav.x_m, state.nav.y_m]);
  if (state.truth && isFinite(state.truth.x_m)) pts.push([state.truth.x_m, state.truth.y_m]);
  for (const p of pts) {
    x0 = Math.min(x0, p[0] - 0.5); x1 = Math.max(x1, p[0] + 0.5);
    y0 = Math.min(y0, p[1] - 0.5); y1 = Math.max(y1, p[1] + 0.5);
  }
  const pad = 30;
  const s = Math.min((canvas.width - 2 * pad) / (x1 - x0), (canvas.height - 2 * pad) / (y1 - y0));
  const ox = (canvas.width - s * (x1 - x0)) / 2, oy = (canvas.height - s * (y1 - y0)) / 2;
  return {
    bed, s,
    x: (wx) => ox + (wx - x0) * s,
    y: (wy) => canvas.height - oy - (wy - y0) * s,
    x0, y0, x1, y1,
  };
}

function polyline(ctx, v, pts) {
  ctx.beginPath();
  pts.forEach((p, i) => (i ? ctx.lineTo(v.x(p[0]), v.y(p[1])) : ctx.moveTo(v.x(p[0]), v.y(p[1]))));
  ctx.stroke();
}

function vehicle(ctx, v, pose, length, color, dashed) {
  if (!pose || !isFinite(pose.x_m) || !isFinite(pose.y_m) || !isFinite(pose.yaw_rad)) return;
  const w = length * 0.83;
  ctx.save();
  ctx.translate(v.x(pose.x_m), v.y(pose.y_m));
  ctx.rotate(-pose.yaw_rad);
  ctx.strokeStyle = color;
  ctx.lineWidth = 2;
  ctx.setLineDash(dashed ? [5, 4] : []);
  const L = length * v.s, W = w * v.s;
  if (!dashed) {
    ctx.fillStyle = color + '33';
    ctx.fillRect(-L / 2, -W / 2, L, W);
  }
  ctx.strokeRect(-L / 2, -W / 2, L, W);
  ctx.beginPath();  // heading arrow
  ctx.moveTo(0, 0);
  ctx.lineTo(L * 0.75, 0);
  ctx.moveTo(L * 0.6, -W * 0.15);
  ctx.lineTo(L * 0.75, 0);
  ctx.lineTo(L * 0.6, W * 0.15);
  ctx.stroke();
  ctx.restore();
}

function drawMap(state) {
  const c = $('map'), ctx = c.getContext('2d');
  ctx.clearRect(0, 0, c.width, c.height);
  const v = viewOf(state, c);
  const [bx0, by0, bx1, by1] = v.bed;
  ctx.fillStyle = '#e8dcc0';
  ctx.fillRect(v.x(bx0), v.y(by1), (bx1 - bx0) * v.s, (by1 - by0) * v.s);
  ctx.strokeStyle = '#8d7b55';
  ctx.lineWidth = 2;
  ctx.strokeRect(v.x(bx0), v.y(by1), (bx1 - bx0) * v.s, (by1 - by0) * v.s);
  // 0.5 m grid, labelled every metre.
  ctx.lineWidth = 1;
  ctx.font = '11px sans-serif';
  ctx.fillStyle = '#666';
  for (let gx = Math.ceil(v.x0 * 2) / 2; gx <= v.x1; gx += 0.5) {
    ctx.strokeStyle = Number.isInteger(gx) ? '#0002' : '#0001';
    polyline(ctx, v, [[gx, v.y0], [gx, v.y1]]);
    if (Number.isInteger(gx)) ctx.fillText(gx + ' m', v.x(gx) + 2, c.height - 4);
  }
  for (let gy = Math.ceil(v.y0 * 2) / 2; gy <= v.y1; gy += 0.5) {
    ctx.strokeStyle = Number.isInteger(gy) ? '#0002' : '#0001';
    polyline(ctx, v, [[v.x0, gy], [v.x1, gy]]);
    if (Number.isInteger(gy)) ctx.fillText(gy + ' m', 2, v.y(gy) - 2);
  }
  const m = state.mission;
  if (m && m.waypoints.length) {
    ctx.strokeStyle = '#1f5fbf';
    ctx.lineWidth = 3;
    ctx.setLineDash(m.loaded ? [] : [8, 6]);
    polyline(ctx, v, m.waypoints);
    ctx.setLineDash([]);
    ctx.fillStyle = '#1f5fbf';
    m.waypoints.forEach((w, i) => {
      ctx.beginPath();
      ctx.arc(v.x(w[0]), v.y(w[1]), 5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillText(String(i), v.x(w[0]) + 6, v.y(w[1]) - 6);
    });
  }
  const length = m && m.vehicle_length_m ? m.vehicle_length_m : 0.9;
  vehicle(ctx, v, state.truth, length, '#2e7d32', true);
  vehicle(ctx, v, state.nav, length, '#e07000', false);
  ctx.lineWidth = 2;  // the trails over the vehicle's outline, so the latest track shows
  if (state.truth_trail.length > 1) {
    ctx.strokeStyle = '#2e7d32';
    ctx.setLineDash([4, 3]);
    polyline(ctx, v, state.truth_trail);
    ctx.setLineDash([]);
  }
  if (state.trail.length > 1) {
    ctx.strokeStyle = '#e07000';
    polyline(ctx, v, state.trail);
  }
  const st = state.status;
  if (st && (st.state === 'running' || st.state === 'paused') && isFinite(st.los[0])) {
    ctx.fillStyle = '#8e24aa';
    ctx.beginPath();
    ctx.arc(v.x(st.los[0]), v.y(st.los[1]), 4, 0, 2 * Math.PI);
    ctx.fill();
  }
}

// --- chart --------------------------------------------------------------------------------
function drawChart(state) {
  const c = $('chart'), ctx = c.getContext('2d');
  ctx.clearRect(0, 0, c.width, c.height);
  const e = state.errors;
  const L = 55, R = 55, T = 10, B = 22, w = c.width - L - R, h = c.height - T - B;
  ctx.strokeStyle = '#999';
  ctx.lineWidth = 1;
  ctx.strokeRect(L, T, w, h);
  ctx.font = '11px sans-serif';
  ctx.fillStyle = '#444';
  if (e.length < 2) {
    ctx.fillText('no errors yet: the chart fills while a mission runs', L + 10, T + h / 2);
    return;
  }
  const t0 = e[0][0], t1 = e[e.length - 1][0];
  const xmax = Math.max(0.02, ...e.map((q) => (q[1] === null ? 0 : Math.abs(q[1])))) * 1.15;
  const hmax = Math.max(1, ...e.map((q) => (q[2] === null ? 0 : Math.abs(q[2] * DEG)))) * 1.15;
  const X = (t) => L + ((t - t0) / Math.max(1e-9, t1 - t0)) * w;
  const Y = (val, max) => T + h / 2 - (val / max) * (h / 2);
  ctx.strokeStyle = '#0003';
  ctx.beginPath();
  ctx.moveTo(L, T + h / 2);
  ctx.lineTo(L + w, T + h / 2);
  ctx.stroke();
  ctx.fillText(fmt(xmax, 3), 4, T + 10);
  ctx.fillText('0', 4, T + h / 2 + 4);
  ctx.fillText(fmt(-xmax, 3), 4, T + h);
  ctx.fillText(fmt(hmax, 1), L + w + 4, T + 10);
  ctx.fillText(fmt(-hmax, 1), L + w + 4, T + h);
  ctx.fillText(fmt(t0, 1) + ' s', L, c.height - 6);
  ctx.fillText(fmt(t1, 1) + ' s', L + w - 40, c.height - 6);
  const series = (idx, max, scale, color) => {
    ctx.strokeStyle = color;
    ctx.lineWidth = 2;
    ctx.beginPath();
    let pen = false;
    for (const q of e) {
      if (q[idx] === null) { pen = false; continue; }
      const px = X(q[0]), py = Y(q[idx] * scale, max);
      if (pen) ctx.lineTo(px, py); else ctx.moveTo(px, py);
      pen = true;
    }
    ctx.stroke();
  };
  series(2, hmax, DEG, '#c62828');
  series(1, xmax, 1, '#1f5fbf');
}

// --- text ---------------------------------------------------------------------------------
function render(state) {
  pollMs = state.poll_ms || pollMs;
  staleS = state.stale_s || staleS;
  setText('vehicle-id', state.vehicle_id);
  setText('domain', String(state.domain));
  setText('bus-time', fmt(state.bus_time_s, 1));
  const link = $('link');
  if (state.link.ok) {
    link.textContent = 'link: ok';
    link.className = 'ok';
  } else {
    link.textContent = state.link.silent_s === null ? 'link: no status yet'
                                                    : 'link: LOST (' + fmt(state.link.silent_s, 1) + ' s)';
    link.className = 'bad';
  }
  const bed = state.bed;
  setText('bed-size', bed.length_m ? bed.length_m + ' m x ' + bed.width_m + ' m' : 'fitted to the mission');

  const st = state.status;
  setText('mission-id', st && st.mission_id ? st.mission_id : '-');
  setText('state', st ? st.state.toUpperCase() : '-');
  setText('progress', st ? fmt(100 * st.progress, 1) : '-');
  $('progress-bar').value = st && isFinite(st.progress) ? st.progress : 0;
  setText('remaining', st ? fmt(st.remaining_m, 2) : '-');
  setText('eta', st ? fmt(st.eta_s, 0) : '-');
  setText('segment', st ? String(st.segment) : '-');
  setText('xte', st ? fmt(st.cross_track_m, 3) : '-');
  setText('heading-err', st && st.heading_error_rad !== null ? fmt(st.heading_error_rad * DEG, 1) : '-');
  setText('reason', st && st.reason ? st.reason : '-');
  setText('stop_cause', st && st.stop_cause && st.stop_cause !== 'none' ? st.stop_cause : '-');

  const n = state.nav;
  setText('nav-x', n ? fmt(n.x_m, 3) : '-');
  setText('nav-y', n ? fmt(n.y_m, 3) : '-');
  setText('nav-yaw', n ? fmt(n.yaw_rad * DEG, 1) : '-');
  setText('nav-speed', n ? fmt(n.speed_m_s, 3) : '-');
  setText('nav-valid', n ? (n.valid ? 'valid' : 'INVALID') + (n.wall_age_s > staleS ? ' (stale)' : '') : '-');
  setText('nav-since-fix', n ? fmt(n.since_fix_s, 2) : '-');
  const t = state.truth;
  setText('truth-x', t ? fmt(t.x_m, 3) : '-');
  setText('truth-y', t ? fmt(t.y_m, 3) : '-');
  setText('truth-yaw', t ? fmt(t.yaw_rad * DEG, 1) : '-');

  // DDS Security: services running without it, certificates ending within 30 days.
  const sec = state.security || {insecure: [], expiring: []};
  const secMsgs = [];
  if (sec.insecure.length) secMsgs.push('no DDS Security: ' + sec.insecure.join(', '));
  for (const e of sec.expiring) {
    secMsgs.push(e.days_left < 0 ? e.service + ' certificate (' + e.identity + ') has expired'
        : e.service + ' certificate (' + e.identity + ') expires in ' + Math.floor(e.days_left) + ' days');
  }
  $('security').hidden = secMsgs.length === 0;
  setText('security', secMsgs.join('; '));

  const ul = $('health');
  const seen = new Set();
  for (const h of state.health) {
    const id = 'health-' + h.service;
    seen.add(id);
    let li = $(id);
    if (!li) {
      li = document.createElement('li');
      li.id = id;
      ul.appendChild(li);
    }
    const shown = h.stale ? 'stale' : h.state;
    li.className = 'h-' + shown;
    li.dataset.service = h.service;
    li.dataset.state = h.state;
    const text = h.service + ' ' + shown.toUpperCase() + (h.error ? ': ' + h.error : '');
    if (li.textContent !== text) {
      li.innerHTML = '';
      li.append(h.service + ' ');
      const b = document.createElement('b');
      b.textContent = shown.toUpperCase();
      li.append(b);
      if (h.error) li.append(': ' + h.error);
    }
  }
  for (const li of [...ul.children]) if (!seen.has(li.id)) li.remove();
  // Samples the station refused (non-finite, out of range, from the future) and refused requests.
  const bad = Object.entries(state.rejected || {}).filter(([, r]) => r.count > 0)
      .map(([topic, r]) => topic + ' ' + r.count + ' (' + r.reason + ')');
  const refused = Object.entries(state.refused_requests || {}).map(([why, n]) => why + ' ' + n);
  setText('rejected', (bad.length ? 'rejected samples: ' + bad.join('; ') : 'rejected samples: none') +
      (refused.length ? '; refused requests: ' + refused.join(', ') : ''));

  const m = state.mission;
  const ol = $('waypoints');
  const wpText = m ? m.waypoints.map((w) => fmt(w[0], 2) + ', ' + fmt(w[1], 2) + ' @ ' + fmt(w[2], 2) + ' m/s') : [];
  setText('wp-count', m ? m.id + ': ' + m.waypoints.length + ' (' + m.source + (m.loaded ? ', loaded' : '') + ')' : 'no mission');
  if (ol.dataset.key !== wpText.join('|')) {
    ol.dataset.key = wpText.join('|');
    ol.innerHTML = '';
    wpText.forEach((text, i) => {
      const li = document.createElement('li');
      li.className = 'wp';
      li.dataset.x = m.waypoints[i][0];
      li.dataset.y = m.waypoints[i][1];
      li.textContent = text;
      ol.appendChild(li);
    });
  }
  $('btn-upload').hidden = !state.can_upload;
  if (waiting) {
    // The station answers a command at once with its number; the vehicle's answer comes with a
    // later state.
    const a = (state.answers || []).find((x) => x.seq === waiting.seq);
    if (a) {
      showAnswer(a);
      done();
    } else if (Date.now() > waiting.until) {
      showAnswer({command: waiting.cmd, accepted: false, error: 'no answer from the station'});
      done();
    }
  } else if (state.last_answer && !pending) {
    showAnswer(state.last_answer);
  }
  drawMap(state);
  drawChart(state);
}

let shownSeq = 0;
function showAnswer(a) {
  // A poll that left before a command was answered must not bring back the older answer.
  if (a.seq !== undefined) {
    if (a.seq < shownSeq) return;
    shownSeq = a.seq;
  }
  const el = $('answer');
  let text;
  if (a.error) {
    text = a.command + ': ' + a.error;
  } else if (a.accepted) {
    text = a.command + ': accepted (' + String(a.state).toUpperCase() + ')';
  } else {
    text = a.command + ': refused: ' + (a.reason || 'no reason given') + ' (' + String(a.state).toUpperCase() + ')';
  }
  setText('answer', text);
  el.className = a.accepted ? 'ok' : 'bad';
}

// --- commands -----------------------------------------------------------------------------
// Every POST carries the station's session token (from GET /api/session, which only a page of
// this station can read) and a JSON body: the station refuses anything else, so that another
// web page the operator has open cannot send commands.
let token = null;
async function session() {
  const r = await fetch('/api/session', {cache: 'no-store'});
  if (!r.ok) throw new Error('session: HTTP ' + r.status);
  token = (await r.json()).token;
}

async function post(url) {
  if (!token) await session();
  const request = () => fetch(url, {
    method: 'POST',
    cache: 'no-store',
    headers: {'Content-Type': 'application/json', 'X-TP-Token': token},
    body: '{}',
  });
  let r = await request();
  if (r.status === 403) {
    // A restarted station has a new token: fetch it once and try again.
    const a = await r.clone().json().catch(() => ({}));
    if (a.reason === 'token') {
      await session();
      r = await request();
    }
  }
  return r;
}

let pending = false;
let waiting = null;  // {cmd, seq, until}: a command sent, its answer not seen yet
function done() {
  document.querySelectorAll('#buttons button').forEach((b) => (b.disabled = false));
  pending = false;
  waiting = null;
}

async function send(cmd) {
  pending = true;
  document.querySelectorAll('#buttons button').forEach((b) => (b.disabled = true));
  setText('answer', cmd + ': waiting for the vehicle...');
  $('answer').className = '';
  try {
    const url = cmd === 'upload' ? '/api/upload' : '/api/command/' + encodeURIComponent(cmd);
    const r = await post(url);
    const a = await r.json();
    if (!a.command) a.command = cmd;
    if (r.status === 202 && a.pending) {
      waiting = {cmd: cmd, seq: a.seq, until: Date.now() + 120000};
      return;
    }
    showAnswer(a);
  } catch (e) {
    showAnswer({command: cmd, accepted: false, error: 'no answer from the station: ' + e.message});
  }
  if (!waiting) done();
}

document.querySelectorAll('#buttons button').forEach((b) => {
  b.addEventListener('click', () => send(b.dataset.cmd));
});

async function poll() {
  try {
    const r = await fetch('/api/state', {cache: 'no-store'});
    if (!r.ok) throw new Error('HTTP ' + r.status);
    render(await r.json());
    setText('conn', 'station: connected');
    $('conn').className = 'ok';
  } catch (e) {
    setText('conn', 'station: no connection (' + e.message + ')');
    $('conn').className = 'bad';
  }
  setTimeout(poll, pollMs);
}
poll();
