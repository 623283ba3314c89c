// Closing a connection whose request body is still arriving, without losing the answer.
//
// A socket closed with unread bytes in its receive queue makes the kernel answer with a
// reset, and a reset makes the peer's kernel drop what it has not yet handed to the
// client, our response included (RFC 9112 §9.6). A client that sends its body at once,
// not waiting for `100 Continue`, is still writing when an early 400 or 413 goes out, so
// it would see the reset instead of the answer. Hence the lingering close (as nginx and
// Apache do it): send the response with `Connection: close`, half-close (FIN) once it is
// flushed, and read and discard whatever the client still sends, until it closes too or a
// bound on bytes or time is reached.

export const LINGER_MS = 10_000;

/**
 * Arranges for `req`'s connection to close lingering after the response now being sent
 * (which must carry `Connection: close`): the rest of the body, up to `maxBytes` and
 * LINGER_MS, is read and dropped, never held.
 */
export function closeLingering(req, maxBytes) {
  const socket = req.socket;
  if (!socket || socket.destroyed) return;
  // node's HTTP server ends a `Connection: close` exchange with socket.destroySoon(), which
  // closes the descriptor as soon as the response is flushed: that is the reset to avoid.
  socket.destroySoon = () => {
    socket.end();
    let dropped = 0;
    const timer = setTimeout(() => socket.destroy(), LINGER_MS).unref();
    socket.once('close', () => clearTimeout(timer));
    req.on('data', (chunk) => {
      dropped += chunk.length;
      if (dropped > maxBytes) socket.destroy();
    });
    req.resume();
  };
}
