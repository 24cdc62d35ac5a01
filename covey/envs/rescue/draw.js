// covey render's drawing of the rescue board (the interface: docs/architecture.md#drawings).
// A frame is GridRescue::frame(): its saved state ({width, height, objects: [[x, y, value]],
// humans: [[x, y, value]], drones: [{x, y, battery, carrying, active, done}], maps: [[code per
// cell x * height + y]], observed: [0/1 per cell], steps, humans_found, humans_delivered,
// converged}) with the parameters a drawing needs (observation_range, comm_radius, comm_metric,
// battery_capacity).
//
// The study's board is drawn by its program, not published; these choices are covey's: x to the
// right and y down (up, action 0, is y - 1), cells some drone has observed white, the others grey,
// the base's cell outlined in green, objects black with their value, humans orange (pale where
// no drone has seen them), each drone a blue disc (hollow once its flight is over) with its index,
// an orange centre when it carries a human, and a battery bar under it; its observed window in
// red, its radio range (the comm_metric's ball: a square, a diamond or a circle) in green.
registerDrawing('rescue', {
  secondsPerStep: 0.25,
  aspect: 1,
  draw(ctx, width, height, frame) {
    const w = frame.width, h = frame.height, top = 24;
    const cell = Math.min(width / w, (height - top) / h);
    const left = (width - cell * w) / 2;
    const px = (x) => left + x * cell, py = (y) => top + y * cell;
    const known = (x, y) => frame.observed[x * h + y] === 1;
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, width, height);
    for (let x = 0; x < w; ++x) {
      for (let y = 0; y < h; ++y) {
        ctx.fillStyle = known(x, y) ? '#ffffff' : '#bdbdbd';
        ctx.fillRect(px(x), py(y), cell, cell);
        ctx.strokeStyle = '#e0e0e0';
        ctx.lineWidth = 1;
        ctx.strokeRect(px(x), py(y), cell, cell);
      }
    }
    ctx.strokeStyle = '#2ca02c';
    ctx.lineWidth = 3;
    ctx.strokeRect(px(0) + 1.5, py(0) + 1.5, cell - 3, cell - 3);
    ctx.font = Math.max(9, cell * 0.3) + 'px sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    frame.objects.forEach(([x, y, v]) => {
      ctx.fillStyle = '#222222';
      ctx.fillRect(px(x) + cell * 0.1, py(y) + cell * 0.1, cell * 0.8, cell * 0.8);
      ctx.fillStyle = '#ffffff';
      ctx.fillText(String(v), px(x) + cell / 2, py(y) + cell / 2);
    });
    frame.humans.forEach(([x, y, v]) => {
      ctx.fillStyle = known(x, y) ? '#ff7f0e' : '#ffd3a8';
      ctx.beginPath();
      ctx.arc(px(x) + cell / 2, py(y) + cell / 2, cell * 0.32, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillStyle = '#000000';
      ctx.fillText(String(v), px(x) + cell / 2, py(y) + cell / 2);
    });
    const r = frame.observation_range, radio = frame.comm_radius;
    frame.drones.forEach((d) => {
      if (!d.active || d.done) return;
      const cx = px(d.x) + cell / 2, cy = py(d.y) + cell / 2;
      ctx.strokeStyle = 'rgba(214, 39, 40, 0.8)';
      ctx.lineWidth = 2;
      ctx.strokeRect(px(d.x - r), py(d.y - r), (2 * r + 1) * cell, (2 * r + 1) * cell);
      ctx.strokeStyle = 'rgba(44, 160, 44, 0.5)';
      ctx.beginPath();
      const reach = (radio + 0.5) * cell;
      if (frame.comm_metric === 'euclidean') {
        ctx.arc(cx, cy, radio * cell, 0, 2 * Math.PI);
      } else if (frame.comm_metric === 'manhattan') {
        ctx.moveTo(cx, cy - reach);
        ctx.lineTo(cx + reach, cy);
        ctx.lineTo(cx, cy + reach);
        ctx.lineTo(cx - reach, cy);
        ctx.closePath();
      } else {
        ctx.rect(cx - reach, cy - reach, 2 * reach, 2 * reach);
      }
      ctx.stroke();
    });
    frame.drones.forEach((d, i) => {
      const cx = px(d.x) + cell / 2, cy = py(d.y) + cell / 2, flying = d.active && !d.done;
      ctx.beginPath();
      ctx.arc(cx, cy, cell * 0.3, 0, 2 * Math.PI);
      ctx.fillStyle = flying ? '#1f77b4' : '#ffffff';
      ctx.fill();
      ctx.strokeStyle = '#1f77b4';
      ctx.lineWidth = 2;
      ctx.stroke();
      if (d.carrying) {
        ctx.fillStyle = '#ff7f0e';
        ctx.beginPath();
        ctx.arc(cx, cy, cell * 0.12, 0, 2 * Math.PI);
        ctx.fill();
      }
      ctx.fillStyle = flying ? '#ffffff' : '#1f77b4';
      ctx.fillText(String(i), cx, cy - cell * 0.16);
      const charge = Math.max(0, Math.min(1, d.battery / frame.battery_capacity));
      ctx.fillStyle = '#dddddd';
      ctx.fillRect(px(d.x) + cell * 0.15, py(d.y) + cell * 0.86, cell * 0.7, cell * 0.08);
      ctx.fillStyle = charge > 0.25 ? '#2ca02c' : '#d62728';
      ctx.fillRect(px(d.x) + cell * 0.15, py(d.y) + cell * 0.86, cell * 0.7 * charge, cell * 0.08);
    });
    let mapped = 0;
    for (let x = 0; x < w; ++x) {
      for (let y = 0; y < h; ++y) mapped += known(x, y) ? 1 : 0;
    }
    ctx.textAlign = 'left';
    ctx.textBaseline = 'alphabetic';
    ctx.font = '12px sans-serif';
    ctx.fillStyle = '#000000';
    ctx.fillText('step ' + frame.steps + '   mapped ' + mapped + ' of ' + w * h + '   found ' + frame.humans_found +
                 '   delivered ' + frame.humans_delivered + (frame.converged ? '   board mapped' : ''), 8, 16);
  }
});
