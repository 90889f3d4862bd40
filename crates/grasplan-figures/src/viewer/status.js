// Status of the page, for people and for tests. Runs first, before the viewer, so that it
// also sees a syntax or run-time error of the viewer script itself:
// - body[data-errors]: the number of script errors (window.onerror, unhandled promise
//   rejections, console.error); their messages are items of the hidden #errors element;
// - body[data-rendered] = "1" is set by the viewer after its first complete frame.
(function () {
  'use strict';
  var body = document.body;
  var count = 0;
  var pending = [];

  function list() {
    return document.getElementById('errors');
  }

  function flush() {
    var box = list();
    if (!box) {
      return;
    }
    while (pending.length > 0) {
      var item = document.createElement('p');
      item.textContent = pending.shift();
      box.appendChild(item);
    }
  }

  function record(message) {
    count += 1;
    body.dataset.errors = String(count);
    pending.push(String(message));
    flush();
  }

  window.addEventListener('error', function (event) {
    var where = event.filename ? ' (' + event.filename + ':' + event.lineno + ')' : '';
    record('error: ' + event.message + where);
  });
  window.addEventListener('unhandledrejection', function (event) {
    var reason = event.reason;
    record('unhandled rejection: ' + (reason && reason.message ? reason.message : String(reason)));
  });
  var consoleError = console.error;
  console.error = function () {
    var parts = [];
    for (var i = 0; i < arguments.length; i += 1) {
      parts.push(String(arguments[i]));
    }
    record('console.error: ' + parts.join(' '));
    consoleError.apply(console, arguments);
  };
  document.addEventListener('DOMContentLoaded', flush);
})();
