// covey render's drawing of the drive scenarios (the interface: docs/architecture.md#drawings).
// A frame is DriveEnv::frame(): {t, length, width, vehicles: [[x, y, heading, slot, standing,
// destination]], destinations: [[x, y]]}, the first frame of an episode also {map: {lanes:
// [[width, x0, y0, x1, y1, ...]], lines: [[x0, y0, x1, y1, kind]]}} (kind 0 the yellow centre
// line, 1 a white continuous or side line, 2 a dash of a broken one).
//
// MetaDrive draws its own 3-D scene; these choices are covey's: the map seen from above, y up
// (MetaDrive 0.4's right-handed frame), lanes grey, lines as MetaDrive colours them; each vehicle
// its 4.5 x 1.85 m box, coloured by how it stands (driving blue, arrived green, crashed red, off
// the road orange, out of steps grey; frozen ones paler), its nose marked, its slot written on it;
// the destinations as rings. The chart counts the vehicles by standing.
registerDrawing('drive', {
  secondsPerStep: 0.1,  // 5 physics sub-steps of 0.02 s
  aspect: 1,
  prepare(episode) {
    const map = (episode.frames[0] || {}).map || {lanes: [], lines: []};
    let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    map.lanes.forEach((l) => {
      for (let i = 1; i + 1 < l.length; i += 2) {
        lo = [Math.min(lo[0], l[i]), Math.min(lo[1], l[i + 1])];
        hi = [Math.max(hi[0], l[i]), Math.max(hi[1], l[i + 1])];
      }
    });
    if (!isFinite(lo[0])) {
      lo = [-50, -50];
      hi = [50, 50];
    }
    return {map: map, lo: lo, hi: hi};
  },
  draw(ctx, width, height, frame, prepared, episode, t) {
    const margin = 20;
    const span = Math.max(prepared.hi[0] - prepared.lo[0], prepared.hi[1] - prepared.lo[1], 1);
    const scale = (Math.min(width, height) - 2 * margin) / span;
    const cx = (prepared.lo[0] + prepared.hi[0]) / 2, cy = (prepared.lo[1] + prepared.hi[1]) / 2;
    const X = (x) => width / 2 + (x - cx) * scale;
    const Y = (y) => height / 2 - (y - cy) * scale;
    ctx.fillStyle = '#eef3e8';
    ctx.fillRect(0, 0, width, height);
    ctx.lineCap = 'butt';
    ctx.strokeStyle = '#9a9a9a';
    prepared.map.lanes.forEach((l) => {
      ctx.lineWidth = l[0] * scale;
      ctx.beginPath();
      for (let i = 1; i + 1 < l.length; i += 2) {
        if (i === 1) ctx.moveTo(X(l[i]), Y(l[i + 1]));
        else ctx.lineTo(X(l[i]), Y(l[i + 1]));
      }
      ctx.stroke();
    });
    const lineColours = ['#e8c000', '#ffffff', '#ffffff'];
    prepared.map.lines.forEach((s) => {
      ctx.strokeStyle = lineColours[s[4]];
      ctx.lineWidth = Math.max(1, 0.15 * scale);
      ctx.beginPath();
      ctx.moveTo(X(s[0]), Y(s[1]));
      ctx.lineTo(X(s[2]), Y(s[3]));
      ctx.stroke();
    });
    ctx.lineWidth = 2;
    (frame.destinations || []).forEach((d) => {
      ctx.strokeStyle = '#2ca02c';
      ctx.beginPath();
      ctx.arc(X(d[0]), Y(d[1]), 2.5 * scale, 0, 2 * Math.PI);
      ctx.stroke();
    });
    const colours = ['#1f77b4', '#2ca02c', '#d62728', '#ff7f0e', '#7f7f7f'];
    const L = frame.length || 4.5, W = frame.width || 1.85;
    ctx.font = Math.max(8, Math.round(1.2 * scale)) + 'px sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    (frame.vehicles || []).forEach((v) => {
      const [x, y, heading, slot, standing] = v;
      ctx.save();
      ctx.translate(X(x), Y(y));
      ctx.rotate(-heading);
      ctx.globalAlpha = slot < 0 ? 0.45 : 1;
      ctx.fillStyle = colours[standing] || '#000000';
      ctx.fillRect(-L / 2 * scale, -W / 2 * scale, L * scale, W * scale);
      ctx.fillStyle = '#ffffff';
      ctx.fillRect((L / 2 - 0.6) * scale, -W / 2 * scale, 0.6 * scale, W * scale);
      ctx.restore();
      if (slot >= 0 && scale > 4) {
        ctx.fillStyle = '#ffffff';
        ctx.fillText(String(slot), X(x), Y(y));
      }
    });
    ctx.fillStyle = '#000000';
    ctx.textAlign = 'left';
    ctx.font = '12px sans-serif';
    ctx.fillText('step ' + frame.t, 8, 14);
  },
  charts(episode) {
    const names = ['driving', 'arrived', 'crashed', 'off the road', 'out of steps'];
    const series = names.map((name, s) => ({
      label: name,
      values: episode.frames.map((f) => (f.vehicles || []).filter((v) => v[4] === s && (s === 0 || v[3] >= 0)).length),
    }));
    return [{title: 'vehicles shown, by standing (finished ones at the step they finish)', series: series}];
  },
});
