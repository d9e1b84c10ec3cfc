// The script of a liegraph.view() page: reads the graph from #liegraph-data
// (typed arrays in base64, see _view.py), fills the Plotly traces that the
// page's figure lists without data, draws them, and switches between the
// start, the solution and both. When the first frame is drawn, <body> gets
// data-liegraph-drawn-ms, milliseconds since navigation start, and the
// times before it: -loaded-ms (the page's HTML with the data read),
// -plotly-ms (plotly.js run), -parsed-ms (the data parsed), -filled-ms (the
// traces made); or, if Plotly failed, data-liegraph-error.
(function () {
  'use strict';
  var ARRAYS = {f4: Float32Array, f8: Float64Array, i4: Int32Array, u1: Uint8Array};
  var plotlyMs = performance.now();  // plotly.js is loaded
  var source = document.getElementById('liegraph-data');
  var payload = JSON.parse(source.textContent);
  source.textContent = '';  // the page need not keep tens of MB of text
  var parsedMs = performance.now();

  function decode(a) {
    if (!a) return null;
    var text = atob(a.b64);
    var bytes = new Uint8Array(text.length);
    for (var i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return new ARRAYS[a.dtype](bytes.buffer);
  }

  var dim = payload.dimension;
  var ids = decode(payload.ids);
  var ends = decode(payload.edges);  // vertex rows, 2 per edge
  var lines = payload.lines.first ? null : decode(payload.lines);
  function lineOf(e) { return lines ? lines[e] : payload.lines.first + e; }
  var kinds = decode(payload.kinds);
  var weights = decode(payload.weights);
  var drawn = payload.drawn_edges.map(decode);  // per kind (null: all of them)
  var markers = payload.marker_edges ? payload.marker_edges.map(decode) : null;  // 2-D
  var markerPoses = decode(payload.marker_poses);
  var odometryRows = decode(payload.odometry_rows);  // 3-D, a long odometry thinned
  var axesRows = decode(payload.axes_rows);
  var edgesOfKind = [[], [], []];
  for (var e = 0; e < kinds.length; ++e) edgesOfKind[kinds[e]].push(e);
  drawn = drawn.map(function (list, kind) { return list || edgesOfKind[kind]; });
  var states = payload.states.map(function (s) {
    return {
      positions: decode(s.positions), chi2: decode(s.chi2), total: s.chi2_total,
      truth: decode(s.truth), axes: s.axes ? s.axes.map(decode) : null,
      summary: s.summary, brief: s.brief, texts: {}
    };
  });

  // Coordinate arrays (x, y[, z]) of n points; point(k, c) is coordinate c
  // of point k.
  function coordinates(n, point) {
    var out = [];
    for (var c = 0; c < dim; ++c) {
      var values = new Float32Array(n);
      for (var k = 0; k < n; ++k) values[k] = point(k, c);
      out.push(values);
    }
    return out;
  }

  // What hovering shows of edge e in a state (made once per edge).
  function edgeText(state, e) {
    var text = state.texts[e];
    if (text !== undefined) return text;
    var chi2 = state.chi2[e];
    var share = state.total > 0 ? 100 * chi2 / state.total : 0;
    text = 'edge ' + ids[ends[2 * e]] + ' → ' + ids[ends[2 * e + 1]] + ', ' +
        (lineOf(e) > 0 ? 'line ' + lineOf(e) : 'made in code') +
        '<br>χ² ' + chi2.toPrecision(4) + ' (|r| ' + Math.sqrt(chi2).toPrecision(3) + '), ' +
        share.toPrecision(2) + ' % of the total';
    var rejected = kinds[e] === 2;
    if (weights) {
      text += '<br>weight ' + weights[e].toPrecision(3) + (rejected ? ', rejected' : ', inlier');
    } else if (payload.outliers_known) {
      text += rejected ? '<br>rejected by the robust solve' : '<br>inlier';
    }
    return (state.texts[e] = text);
  }

  // The points of a list of edges as one line: an edge that starts where
  // the previous one ended continues it (a chain of odometry is one point
  // per pose), any other starts after a gap (NaN). pose[k] is point k's
  // vertex row (-1: a gap); before[k] and after[k] the edges that end and
  // start there (-1: none), so that hovering a point names its edges.
  function chain(list) {
    var n = list.length, count = 0, k;
    for (k = 0; k < n; ++k) {
      var joined = k > 0 && ends[2 * list[k]] === ends[2 * list[k - 1] + 1];
      count += joined ? 1 : (k > 0 ? 3 : 2);
    }
    var pose = new Int32Array(count), before = new Int32Array(count),
        after = new Int32Array(count), at = 0;
    for (k = 0; k < n; ++k) {
      var e = list[k];
      if (!(k > 0 && ends[2 * e] === ends[2 * list[k - 1] + 1])) {
        if (k > 0) { pose[at] = before[at] = after[at] = -1; ++at; }
        pose[at] = ends[2 * e]; before[at] = -1; ++at;
      }
      after[at - 1] = e;
      pose[at] = ends[2 * e + 1]; before[at] = e; after[at] = -1; ++at;
    }
    return {pose: pose, before: before, after: after};
  }

  // A thinned odometry's points: every k-th pose; hovering one names it.
  function thinnedOdometry() {
    var none = new Int32Array(odometryRows.length).fill(-1);
    return {pose: odometryRows, before: none, after: none,
            note: payload.odometry_note};
  }

  // The traces' data, made when a trace is first shown.
  function fill(trace) {
    var m = trace.meta, state = states[m.state], p = state.positions, xyz;
    if (m.filled) return;
    m.filled = true;
    var at = function (row, c) { return p[dim * row + c]; };
    if (m.fill === 'edges') {
      var points = m.kind === 0 && odometryRows ? thinnedOdometry() : chain(drawn[m.kind]);
      xyz = coordinates(points.pose.length, function (k, c) {
        return points.pose[k] < 0 ? NaN : at(points.pose[k], c);
      });
      if (m.hover) {  // 3-D: hovering a line shows its nearest point
        trace.customdata = Array.prototype.map.call(points.pose, function (row, k) {
          if (row < 0) return null;
          var b = points.before[k], a = points.after[k];
          if (points.note) return [ids[row], points.note];
          return [ids[row], [b >= 0 ? edgeText(state, b) : '', a >= 0 ? edgeText(state, a) : '']
              .filter(Boolean).join('<br>')];
        });
      }
      if (payload.color_by === 'residual' && m.kind !== 2 && dim === 3) {
        trace.line.color = Array.prototype.map.call(points.pose, function (row, k) {
          var e = points.after[k] >= 0 ? points.after[k] : points.before[k];
          return e < 0 ? 0 : Math.log10(Math.max(state.chi2[e], 1e-12));
        });
      }
    } else if (m.fill === 'midpoints') {  // 2-D
      var list = markers[m.kind];
      xyz = coordinates(list.length, function (k, c) {
        return 0.5 * (at(ends[2 * list[k]], c) + at(ends[2 * list[k] + 1], c));
      });
      trace.customdata = Array.prototype.map.call(list, function (e) {
        return edgeText(state, e);
      });
      if (m.residual) {
        trace.marker.color = Array.prototype.map.call(list, function (e) {
          return Math.log10(Math.max(state.chi2[e], 1e-12));
        });
      }
    } else if (m.fill === 'poses') {  // 2-D
      xyz = coordinates(markerPoses.length, function (k, c) { return at(markerPoses[k], c); });
      trace.customdata = Array.prototype.map.call(markerPoses, function (row) { return ids[row]; });
    } else if (m.fill === 'truth') {  // in id order, as the trajectory was driven
      xyz = coordinates(state.truth.length / dim, function (k, c) {
        return state.truth[dim * k + c];
      });
    } else if (m.fill === 'axis') {  // base, tip, gap
      var tips = state.axes[m.axis];
      xyz = coordinates(3 * axesRows.length, function (k, c) {
        var s = (k / 3) | 0, r = k % 3;
        return r === 0 ? at(axesRows[s], c) : r === 1 ? tips[dim * s + c] : NaN;
      });
    }
    trace.x = xyz[0];
    trace.y = xyz[1];
    if (dim === 3) trace.z = xyz[2];
  }

  function titleFor(mode) {
    var shown = mode === 'both' ? states : [states[mode === 'solved' ? 1 : 0]];
    return payload.title + '<br><sub>' + shown.map(function (s) {
      return mode === 'both' ? s.brief : s.summary;
    }).join('  |  ') + '</sub>';
  }

  var figure = payload.figure;
  var first = states.length - 1;  // the solution, if given
  figure.data.forEach(function (trace) {
    trace.visible = trace.meta.state === first;
    if (trace.visible) fill(trace);
    else trace.x = trace.y = trace.z = [];
  });
  figure.layout.title = {text: titleFor(first === 1 ? 'solved' : 'start'), x: 0.01};
  var filledMs = performance.now();

  var div = document.getElementById('liegraph-view');
  // WebGL at the screen's own resolution (Plotly's default, twice that, is
  // four times the pixels to fill for nothing on a screen of ratio 1).
  var config = {responsive: true, displaylogo: false,
                plotGlPixelRatio: Math.min(4, Math.max(1, window.devicePixelRatio || 1))};
  Plotly.newPlot(div, figure.data, figure.layout, config)
      .then(function () {
        // Two animation frames: the scene has been drawn at least once.
        requestAnimationFrame(function () {
          requestAnimationFrame(function () {
            var marks = {loaded: window.liegraphLoadedMs, plotly: plotlyMs, parsed: parsedMs,
                         filled: filledMs};
            Object.keys(marks).forEach(function (name) {
              document.body.setAttribute('data-liegraph-' + name + '-ms', marks[name].toFixed(0));
            });
            document.body.setAttribute('data-liegraph-drawn-ms', performance.now().toFixed(0));
          });
        });
      }, function (error) {  // for whoever checks the page (tests)
        document.body.setAttribute('data-liegraph-error', String(error && error.stack || error));
        throw error;
      });

  // The buttons: which states show. A layer hidden from the legend stays
  // hidden; with both, the start is faint and has no legend entries.
  div.on('plotly_buttonclicked', function (event) {
    var mode = event.button.args[0];
    var hidden = {};
    div.data.forEach(function (t) {
      if (t.visible === 'legendonly') hidden[t.legendgroup] = true;
    });
    var visible = [], legend = [], opacity = [];
    div.data.forEach(function (t) {
      var s = t.meta.state;
      var on = mode === 'both' || (s === 1) === (mode === 'solved');
      if (on) fill(t);
      visible.push(on ? (hidden[t.legendgroup] ? 'legendonly' : true) : false);
      legend.push(t.meta.legend && on && !(mode === 'both' && s === 0));
      opacity.push(mode === 'both' && s === 0 ? 0.3 * t.meta.opacity : t.meta.opacity);
    });
    Plotly.update(div, {visible: visible, showlegend: legend, opacity: opacity},
                  {'title.text': titleFor(mode)});
  });
})();
