// covey render's player: the page around a family's drawing (docs/architecture.md#drawings).
// REPLAY (written by render_command.cpp) holds the episodes as covey/eval/replay.h records them;
// DRAWINGS the families' drawings, which registerDrawing() (defined before them) collected.
// Opened with #play in its address, the page starts playing at once (the browser test does); with
// #frame=N it opens at frame N.
(function () {
  const drawing = DRAWINGS[REPLAY.family] || DRAWINGS.generic;
  const palette = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf',
                   '#7f7f7f', '#bcbd22'];
  const $ = id => document.getElementById(id);
  const canvas = $('world');
  const ctx = canvas.getContext('2d');
  let episode = null, prepared = null, t = 0, timer = null, charts = [];

  function fmt(v) {
    if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(4);
    if (Array.isArray(v)) return '[' + v.map(fmt).join(', ') + ']';
    return String(v);
  }

  // The vertical line at the frame shown, on every chart.
  const cursor = {
    id: 'cursor',
    afterDatasetsDraw(chart) {
      const x = chart.scales.x.getPixelForValue(t);
      const area = chart.chartArea;
      chart.ctx.save();
      chart.ctx.strokeStyle = 'rgba(0, 0, 0, 0.5)';
      chart.ctx.beginPath();
      chart.ctx.moveTo(x, area.top);
      chart.ctx.lineTo(x, area.bottom);
      chart.ctx.stroke();
      chart.ctx.restore();
    }
  };

  function chart(title, series, first) {
    const box = document.createElement('div');
    box.className = 'chart';
    const c = document.createElement('canvas');
    box.appendChild(c);
    $('charts').appendChild(box);
    charts.push(new Chart(c, {
      type: 'line',
      data: {datasets: series.map((s, i) => ({
        label: s.label, data: s.values.map((y, k) => ({x: k + first, y: y})),
        borderColor: palette[i % palette.length], backgroundColor: palette[i % palette.length],
        borderWidth: 1.5, pointRadius: 0}))},
      options: {animation: false, parsing: false, normalized: true,
                plugins: {title: {display: true, text: title}},
                scales: {x: {type: 'linear', min: 0, max: episode.frames.length - 1,
                             title: {display: true, text: 'step'}}}},
      plugins: [cursor]
    }));
  }

  function buildCharts() {
    charts.forEach(c => c.destroy());
    charts = [];
    $('charts').innerHTML = '';
    const groups = [...new Set(REPLAY.agents.map(a => a.group))];
    groups.forEach(g => {
      const series = [];
      REPLAY.agents.forEach((a, i) => {
        if (a.group === g) series.push({label: a.name, values: episode.rewards.map(r => r[i])});
      });
      chart('reward per step: ' + g, series, 1);
    });
    REPLAY.metric_names.forEach((m, i) => chart(m + ' (episode so far)', [{label: m, values: episode.metrics.map(v => v[i])}], 1));
    if (drawing.charts) drawing.charts(episode).forEach(c => chart(c.title, c.series, 0));
  }

  function fitCanvas() {
    const width = Math.min(560, Math.max(320, $('view').clientWidth - 560));
    canvas.width = width;
    canvas.height = Math.round(width * (drawing.aspect || 1));
  }

  function show(step) {
    t = Math.max(0, Math.min(episode.frames.length - 1, step));
    drawing.draw(ctx, canvas.width, canvas.height, episode.frames[t], prepared, episode, t);
    $('frame').textContent = String(t);
    $('scrub').value = String(t);
    const rows = $('agents-body');
    rows.innerHTML = '';
    REPLAY.agents.forEach((a, i) => {
      let sum = 0;
      for (let k = 0; k < t; ++k) sum += episode.rewards[k][i];
      const cells = [a.name, a.group, t > 0 ? fmt(episode.actions[t - 1][i]) : '',
                     t > 0 ? fmt(episode.rewards[t - 1][i]) : '', fmt(sum),
                     t > 0 ? (episode.active[t - 1][i] ? 'yes' : 'no') : 'yes'];
      const tr = document.createElement('tr');
      cells.forEach(text => { const td = document.createElement('td'); td.textContent = text; tr.appendChild(td); });
      rows.appendChild(tr);
    });
    const m = $('metrics-now');
    m.textContent = t > 0 ? REPLAY.metric_names.map((name, i) => name + ' ' + fmt(episode.metrics[t - 1][i])).join('   ') : '';
    charts.forEach(c => c.draw());
  }

  function pause() {
    if (timer !== null) clearTimeout(timer);
    timer = null;
    $('play').textContent = 'play';
  }

  function tick() {
    if (t >= episode.frames.length - 1) { pause(); return; }
    show(t + 1);
    timer = setTimeout(tick, 1000 * drawing.secondsPerStep / Number($('speed').value));
  }

  function play() {
    if (t >= episode.frames.length - 1) show(0);
    $('play').textContent = 'pause';
    timer = setTimeout(tick, 1000 * drawing.secondsPerStep / Number($('speed').value));
  }

  function load(index) {
    pause();
    episode = REPLAY.episodes[index];
    prepared = drawing.prepare ? drawing.prepare(episode) : null;
    $('scrub').max = String(episode.frames.length - 1);
    $('last').textContent = String(episode.frames.length - 1);
    $('returns').textContent = Object.entries(episode.returns).map(([g, r]) => g + ' return ' + fmt(r)).join('   ');
    buildCharts();
    show(0);
  }

  REPLAY.episodes.forEach((e, i) => {
    const o = document.createElement('option');
    o.value = String(i);
    o.textContent = 'episode ' + e.episode + ' (' + Object.entries(e.returns).map(([g, r]) => g + ' ' + fmt(r)).join(', ') + ')';
    $('episode').appendChild(o);
  });
  $('episode').addEventListener('change', () => load(Number($('episode').value)));
  $('play').addEventListener('click', () => (timer === null ? play() : pause()));
  $('back').addEventListener('click', () => { pause(); show(t - 1); });
  $('next').addEventListener('click', () => { pause(); show(t + 1); });
  $('scrub').addEventListener('input', () => { pause(); show(Number($('scrub').value)); });
  $('source').textContent = REPLAY.source;
  $('params').textContent = REPLAY.params;
  fitCanvas();
  load(0);
  $('status').textContent = 'drawn';
  const at = /^#frame=(\d+)$/.exec(location.hash);
  if (at) show(Number(at[1]));
  if (location.hash === '#play') play();
})();
