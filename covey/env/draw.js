// covey render's drawing for a family without its own draw.js (docs/architecture.md#drawings):
// the frame's JSON (by default the env's saved state), printed.
registerDrawing('generic', {
  secondsPerStep: 0.25,
  aspect: 0.6,
  draw(ctx, width, height, frame) {
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, width, height);
    ctx.fillStyle = '#000000';
    ctx.font = '12px monospace';
    JSON.stringify(frame, null, 1).split('\n').forEach((line, i) => ctx.fillText(line, 8, 16 + 14 * i));
  }
});
