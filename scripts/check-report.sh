#!/usr/bin/env bash
# Render the HTML report of `stallflutter reproduce --out DIR` in a real browser (headless
# Chromium) and check it:
#   * every <img> has loaded (complete and naturalWidth > 0), every figure inlined as <svg> has
#     a non-empty box and drawn content,
#   * nothing overflows the page horizontally (document.documentElement.scrollWidth <= innerWidth)
#     at a 1280 px wide window (set WIDTH=... for another width),
#   * no console error, no uncaught exception, no resource that failed to load.
#
# Usage: bash scripts/check-report.sh [DIR]
#   DIR: a `reproduce --out` folder with report.html; default: runs
#   `target/release/stallflutter reproduce --out target/check-report` first (builds it if needed).
# Needs Chromium (Debian: `apt-get install chromium`; found as $CHROMIUM, `chromium` or
# `chromium-browser`). Exits 0 if every check passes, 1 if one fails, 2 on a usage error.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

browser="${CHROMIUM:-}"
if [[ -z "$browser" ]]; then
    browser="$(command -v chromium || command -v chromium-browser || true)"
fi
if [[ -z "$browser" ]]; then
    echo "check-report: Chromium not found (install it: apt-get install chromium, or set CHROMIUM)" >&2
    exit 2
fi

if [[ $# -ge 1 ]]; then
    dir="$1"
else
    dir="$root/target/check-report"
    cargo build --release -p stallflutter-cli
    "$root/target/release/stallflutter" reproduce --out "$dir" >/dev/null
fi
report="$dir/report.html"
if [[ ! -f "$report" ]]; then
    echo "check-report: $report not found (run stallflutter reproduce --out $dir)" >&2
    exit 2
fi
width="${WIDTH:-1280}"

# A copy of the report, in the same folder (so that its relative figure paths resolve), with a
# probe script first in <head>: it records console errors, uncaught exceptions and failed
# resource loads from the start, and at the load event writes its findings into the page,
# which Chromium then prints (--dump-dom).
probe="$dir/.check-report-$$.html"
trap 'rm -f "$probe"' EXIT
python3 - "$report" "$probe" <<'PY'
import sys
src, dst = sys.argv[1], sys.argv[2]
html = open(src, encoding="utf-8").read()
probe = r"""<script>
(function () {
  var problems = [], M = "CHECK" + "-REPORT";  // split: the page's source must not match
  var origError = console.error;
  console.error = function () {
    problems.push("console.error: " + Array.prototype.join.call(arguments, " "));
    origError.apply(console, arguments);
  };
  window.addEventListener("error", function (e) {
    var t = e.target;
    if (t && t !== window && (t.src || t.href)) {
      problems.push("failed to load: " + (t.src || t.href));
    } else {
      problems.push("uncaught error: " + e.message);
    }
  }, true);
  window.addEventListener("load", function () {
    var imgs = document.images, ok = 0;
    for (var i = 0; i < imgs.length; i++) {
      if (imgs[i].complete && imgs[i].naturalWidth > 0) { ok++; }
      else { problems.push("image not loaded: " + imgs[i].getAttribute("src")); }
    }
    // Figures inlined as SVG: rendered with a non-empty box, with drawn content, and inside
    // the window's width.
    var svgs = Array.prototype.filter.call(document.querySelectorAll("svg"), function (s) {
      return !s.parentElement.closest("svg");
    });
    var svgOk = 0;
    svgs.forEach(function (s, i) {
      var r = s.getBoundingClientRect();
      if (!(r.width > 0 && r.height > 0)) {
        problems.push("inline SVG figure " + (i + 1) + " has an empty box");
      } else if (!s.querySelector("path, line, polyline, polygon, rect, circle, text")) {
        problems.push("inline SVG figure " + (i + 1) + " draws nothing");
      } else if (r.right > window.innerWidth + 0.5) {
        problems.push("inline SVG figure " + (i + 1) + " overflows: right edge " + r.right);
      } else { svgOk++; }
    });
    var sw = document.documentElement.scrollWidth, iw = window.innerWidth;
    if (sw > iw) { problems.push("horizontal overflow: scrollWidth " + sw + " > innerWidth " + iw); }
    var out = document.createElement("pre");
    out.id = "check-report-result";
    out.textContent = M + " images=" + imgs.length + " loaded=" + ok +
      " svg_figures=" + svgs.length + " svg_drawn=" + svgOk +
      " scrollWidth=" + sw + " innerWidth=" + iw + "\n" +
      problems.map(function (p) { return M + "-PROBLEM " + p; }).join("\n");
    document.body.appendChild(out);
  });
})();
</script>"""
i = html.find("<head>")
if i < 0:
    sys.exit("check-report: report.html has no <head>")
i += len("<head>")
open(dst, "w", encoding="utf-8").write(html[:i] + probe + html[i:])
PY

log="$(mktemp)"
dom="$(mktemp)"
trap 'rm -f "$probe" "$log" "$dom"' EXIT
# --no-sandbox: Chromium refuses to start its sandbox as root (CI runs as root).
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --window-size="$width,900" --allow-file-access-from-files \
    --enable-logging=stderr --v=0 --virtual-time-budget=20000 \
    --dump-dom "file://$(cd "$(dirname "$probe")" && pwd)/$(basename "$probe")" \
    >"$dom" 2>"$log" || { echo "check-report: Chromium failed:" >&2; tail -20 "$log" >&2; exit 1; }

summary="$(grep -o 'CHECK-REPORT images=[^<]*' "$dom" | head -1 || true)"
if [[ -z "$summary" ]]; then
    echo "check-report: the probe did not run (no result in the rendered page)" >&2
    tail -20 "$log" >&2
    exit 1
fi
problems="$(grep -o 'CHECK-REPORT-PROBLEM [^<]*' "$dom" || true)"
# Console messages of level error that Chromium logged itself (e.g. before the probe ran).
console="$(grep -E 'CONSOLE.*(Uncaught|Error)' "$log" || true)"
images="$(sed -E 's/.*images=([0-9]+).*/\1/' <<<"$summary")"
svgs="$(sed -E 's/.*svg_figures=([0-9]+).*/\1/' <<<"$summary")"
[[ "$images" =~ ^[0-9]+$ ]] || images=0
[[ "$svgs" =~ ^[0-9]+$ ]] || svgs=0
echo "$report at ${width} px: ${summary#CHECK-REPORT }"
status=0
if [[ $((images + svgs)) -lt 1 ]]; then
    echo "FAIL: the report has no figure" >&2
    status=1
fi
if [[ -n "$problems" ]]; then
    sed 's/^CHECK-REPORT-PROBLEM /FAIL: /' <<<"$problems" | sed 's/&gt;/>/g; s/&lt;/</g; s/&amp;/\&/g' >&2
    status=1
fi
if [[ -n "$console" ]]; then
    echo "FAIL: console errors:" >&2
    echo "$console" >&2
    status=1
fi
if [[ $status == 0 ]]; then
    echo "ok: every figure loads, no horizontal overflow, no console error"
fi
exit $status
