/* A live page (taskhier monitor): reads the server's Server-Sent Events at /events and hands
 * each message to window.taskhierLive(message), which the domain's script defines (soccer:
 * kind frame / event / tree; an engine: kind tick). A message of kind "end" closes the
 * stream. window.taskhierViewer.received() counts the messages so far. */
"use strict";

(() => {
  let received = 0;
  let ended = false;
  const source = new EventSource("events");
  source.onmessage = (message) => {
    const data = JSON.parse(message.data);
    received += 1;
    if (data.kind === "end") {
      ended = true;
      source.close();
      document.title += " (ended)";
      return;
    }
    window.taskhierLive(data);
  };
  window.taskhierViewer.received = () => received;
  window.taskhierViewer.ended = () => ended;
})();
