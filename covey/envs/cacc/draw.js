// covey render's drawing of the CACC platoons (the interface: docs/architecture.md#drawings).
// A frame is CaccEnv::frame(): {t, collision, headway_m: [n], velocity_mps: [n], accel_mps2: [n],
// leader_velocity_mps}.
//
// The reference draws nothing, so these choices are covey's: the platoon drives right on a grey
// strip, the external leader in dark grey and vehicle_0..vehicle_{n-1} behind it in blue (red
// once the platoon has collided); vehicle i's front is its headway behind the front of the one
// ahead, each drawn as a 4 m box behind its front (the reference models points; the box only
// shows where they are); the leader's position is its speed integrated (trapezoidal, as the
// headways are), which moves the lane marks 10 m apart. The scale fits the longest platoon of
// the episode. Above each vehicle its speed (m/s), below each gap its headway (m). Curves over
// time: every vehicle's headway, and every speed with the leader's.
registerDrawing('cacc', {
  secondsPerStep: 0.1,  // control_interval_sec
  aspect: 0.3,
  prepare(episode) {
    const travelled = [0];
    let longest = 1;
    episode.frames.forEach((f, t) => {
      if (t > 0) {
        const before = episode.frames[t - 1];
        travelled.push(travelled[t - 1] + 0.05 * (before.leader_velocity_mps + f.leader_velocity_mps));
      }
      longest = Math.max(longest, f.headway_m.reduce((a, b) => a + b, 0));
    });
    return {travelled: travelled, longest: longest};
  },
  draw(ctx, width, height, frame, prepared, episode, t) {
    const margin = 40, boxM = 4;
    const scale = (width - 2 * margin) / (prepared.longest + 2 * boxM);
    const front = width - margin;  // the leader's front, in pixels
    const roadTop = height * 0.35, roadHeight = height * 0.3, mid = roadTop + roadHeight / 2;
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, width, height);
    ctx.fillStyle = '#d9d9d9';
    ctx.fillRect(0, roadTop, width, roadHeight);
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 3;
    const shift = (prepared.travelled[t] % 10) * scale;
    for (let x = front + shift; x > -10 * scale; x -= 10 * scale) {
      ctx.beginPath();
      ctx.moveTo(x, mid);
      ctx.lineTo(x - 4 * scale, mid);
      ctx.stroke();
    }
    ctx.font = '12px sans-serif';
    ctx.textAlign = 'center';
    const vehicle = (x, colour, label) => {
      ctx.fillStyle = colour;
      ctx.fillRect(x - boxM * scale, mid - roadHeight * 0.2, boxM * scale, roadHeight * 0.4);
      ctx.fillStyle = '#000000';
      ctx.fillText(label, x - boxM * scale / 2, roadTop - 6);
    };
    vehicle(front, '#555555', 'leader ' + frame.leader_velocity_mps.toFixed(1));
    let x = front;
    frame.headway_m.forEach((h, i) => {
      const behind = x - h * scale;
      ctx.fillStyle = '#000000';
      ctx.fillText(h.toFixed(1) + ' m', (x + behind) / 2 - boxM * scale / 2, roadTop + roadHeight + 16);
      vehicle(behind, frame.collision ? '#d62728' : '#1f77b4', frame.velocity_mps[i].toFixed(1));
      x = behind;
    });
    ctx.textAlign = 'left';
    ctx.fillStyle = frame.collision ? '#d62728' : '#000000';
    ctx.fillText('t = ' + (frame.t * 0.1).toFixed(1) + ' s' + (frame.collision ? '   collision' : '') +
                 '   speeds in m/s above, headways below', 8, 16);
  },
  charts(episode) {
    const n = episode.frames[0].headway_m.length;
    const series = (field) => Array.from({length: n}, (_, i) => ({
      label: 'vehicle_' + i, values: episode.frames.map(f => f[field][i])}));
    const speeds = series('velocity_mps');
    speeds.unshift({label: 'leader', values: episode.frames.map(f => f.leader_velocity_mps)});
    return [{title: 'headway (m)', series: series('headway_m')}, {title: 'speed (m/s)', series: speeds}];
  }
});
