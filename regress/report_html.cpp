// report.html: one self-contained page (styles and script inline, images beside it).
#include <cinttypes>
#include <cstdio>

#include "regress/report.h"

namespace flurry::regress {
namespace {

// The page's head: hovering over the golden shows the new image in its place (Blender's
// report), so a moved sprite jumps out where side by side it hides.
// clang-format off
constexpr const char* kHead = R"html(<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>flurry regress: %s</title>
<style>
body{font:14px sans-serif;margin:1em;background:#fafafa}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top}
tr.fail td.verdict{background:#f8c0c0}tr.error td.verdict{background:#e0a0ff}
tr.warning td.verdict{background:#fff0a0}tr.pass td.verdict{background:#c8f0c8}
img{image-rendering:pixelated;max-width:320px;cursor:pointer;display:block}
td.metrics{font-family:monospace;white-space:pre}
</style>
<script>
// Hovering shows the new frame in the golden's place; a click pins it until the next click.
function show(img,fresh){img.src=fresh?img.dataset.fresh:img.dataset.golden;
img.title=fresh?"new (click: pin or unpin)":"golden (hover: new)";}
function pin(img){img.dataset.pinned=img.dataset.pinned==="1"?"0":"1";
show(img,img.dataset.pinned==="1");}
</script></head><body>
<h1>flurry regress: %s</h1>
<p>%d frames: %d failed, %d could not run. Exit code %d. GL: %s (%s); flurry %s; %.2f s.</p>
<table id="results"><tr><th>frame</th><th>verdict</th><th>golden (hover: new; click: pin)</th>
<th>new</th><th>diff</th><th>metrics</th></tr>
)html";
// clang-format on

std::string rowClass(Verdict v) {
  if (v == Verdict::CouldNotRun) return "error";
  if (isFailure(v)) return "fail";
  return v == Verdict::Warning ? "warning" : "pass";
}

// A cell with the image at `src`; with `fresh`, hovering shows that image instead (kHead's script).
std::string image(const std::string& src, const std::string& fresh) {
  if (src.empty()) return "<td>none</td>";
  if (fresh.empty()) return "<td><img src=\"" + escapeMarkup(src) + "\"></td>";
  return "<td><img class=\"swap\" src=\"" + escapeMarkup(src) + "\" data-golden=\"" +
         escapeMarkup(src) + "\" data-fresh=\"" + escapeMarkup(fresh) +
         "\" title=\"golden (hover: new)\" onmouseenter=\"show(this,true)\" "
         "onmouseleave=\"show(this,this.dataset.pinned==='1')\" onclick=\"pin(this)\"></td>";
}

// The figures, or what is known of a frame that was not compared: its state, if it was drawn
// (a case that could not run has none, and shows none rather than zeros).
std::string metrics(const FrameResult& r) {
  if (r.compared) return escapeMarkup(metricsText(r));
  if (!r.stateHash) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "state %016" PRIx64, *r.stateHash);
  return buffer;
}

std::string row(const FrameResult& r) {
  char when[96] = "";
  if (r.frame && r.time)
    std::snprintf(when, sizeof when, "<br>frame %" PRId64 ", %.4g s", *r.frame, *r.time);
  return "<tr class=\"" + rowClass(r.verdict) + "\" data-verdict=\"" + verdictName(r.verdict) +
         "\"><td><b>" + escapeMarkup(r.name) + "</b>" + when + "</td><td class=\"verdict\"><b>" +
         verdictName(r.verdict) + "</b><br>" + escapeMarkup(r.why) + "</td>" +
         image(r.goldenImage, r.newImage) + image(r.newImage, "") + image(r.diff, "") +
         "<td class=\"metrics\">" + metrics(r) + "</td></tr>\n";
}

}  // namespace

std::string reportHtml(const RunInfo& run, const std::vector<FrameResult>& sorted) {
  int failed = 0, errors = 0;
  for (const FrameResult& r : sorted) {
    failed += isFailure(r.verdict);
    errors += r.verdict == Verdict::CouldNotRun;
  }
  const std::string suite = escapeMarkup(run.suite);
  std::vector<char> head(4096 + 2 * suite.size() + run.glRenderer.size() + run.glVersion.size());
  std::snprintf(head.data(), head.size(), kHead, suite.c_str(), suite.c_str(), int(sorted.size()),
                failed, errors, run.exitCode, escapeMarkup(run.glRenderer).c_str(),
                escapeMarkup(run.glVersion).c_str(), escapeMarkup(run.flurryVersion).c_str(),
                run.seconds);
  std::string out = head.data();
  for (const FrameResult& r : sorted) out += row(r);
  return out + "</table>\n</body></html>\n";
}

}  // namespace flurry::regress
