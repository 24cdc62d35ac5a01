// covey render's drawing of the MPE family (the interface: docs/architecture.md#drawings).
// A frame is MpeEnv::frame(): {t, continuous_actions, entities: [{name, agent, p_pos, size,
// color, c?}]}.
//
// As the reference draws (PettingZoo's simple_env.py draw()): a white field, every entity a
// circle filled with its colour times 200 (of 255) and outlined in black, agents first, then
// landmarks, in entity order; the view spans 0.9 of the half-width per camera range; y grows
// upwards; each speaking agent's message on its own line from the bottom left, "NAME sends WORD",
// WORD "_" while its c is all zeros, else the letter of c's largest channel (discrete actions) or
// c's numbers to 2 decimals (continuous). Where covey departs from it, for watching rather than
// for pixels: the camera range is the largest |coordinate| over the whole episode (the reference
// takes each frame's, so its view jumps); circles are drawn to scale (the reference's radius is
// size * 350 pixels whatever the zoom); each agent's name is written beside it in grey.
registerDrawing('mpe', {
  secondsPerStep: 0.1,  // World.dt
  aspect: 1,
  prepare(episode) {
    let range = 1e-9;
    for (const f of episode.frames) {
      for (const e of f.entities) range = Math.max(range, Math.abs(e.p_pos[0]), Math.abs(e.p_pos[1]));
    }
    return {range: range};
  },
  draw(ctx, width, height, frame, prepared) {
    const alphabet = 'ABCDEFGHIJKLMNOPQRSTUVWXYZ';
    const scale = 0.9 * Math.min(width, height) / 2 / prepared.range;
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, width, height);
    ctx.font = '12px sans-serif';
    let line = 0;
    for (const e of frame.entities) {
      const x = width / 2 + e.p_pos[0] * scale, y = height / 2 - e.p_pos[1] * scale;
      const c = e.color.map(v => Math.max(0, Math.min(255, Math.round(v * 200))));
      ctx.beginPath();
      ctx.arc(x, y, Math.max(1, e.size * scale), 0, 2 * Math.PI);
      ctx.fillStyle = `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
      ctx.fill();
      ctx.lineWidth = 1;
      ctx.strokeStyle = '#000000';
      ctx.stroke();
      if (!e.agent) continue;
      ctx.fillStyle = '#777777';
      ctx.fillText(e.name, x + e.size * scale + 2, y - 2);
      if (!e.c) continue;
      let word = '_';
      if (e.c.some(v => v !== 0)) {
        word = frame.continuous_actions ? '[' + e.c.map(v => v.toFixed(2)).join(',') + ']'
                                        : alphabet[e.c.indexOf(Math.max(...e.c))];
      }
      ctx.fillStyle = '#000000';
      ctx.fillText(e.name + ' sends ' + word, width * 0.05, height * 0.95 - height * 0.05 * line);
      ++line;
    }
  }
});
