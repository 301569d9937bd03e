// report.html: one self-contained page (styles and script inline, images beside it).
#include <algorithm>
#include <cinttypes>
#include <cstdio>

#include "regress/judge.h"
#include "regress/report.h"

namespace flurry::regress {
namespace {

// The page's head: hovering over the golden shows the new image in its place (Blender's
// report), so a moved sprite jumps out where side by side it hides. Each frame is two rows: its
// images, then its reason, figures and commands across the whole width, wrapped: in one row
// the metrics column ran off a 1200 px window beside three frames.
// clang-format off
constexpr const char* kHead = R"html(<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>flurry regress: %s</title>
<style>
body{font:14px sans-serif;margin:1em;background:#fafafa}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top}
td.frame{width:9em;overflow-wrap:anywhere}
tr.fail td.verdict{background:#f8c0c0}tr.error td.verdict{background:#e0a0ff}
tr.warning td.verdict{background:#fff0a0}tr.pass td.verdict{background:#c8f0c8}
img{image-rendering:pixelated;max-width:100%%;cursor:pointer;display:block}
div.zoom{image-rendering:pixelated;background-repeat:no-repeat;border:1px solid #888;
margin-top:4px}
td.details{font-family:monospace;white-space:pre-wrap;overflow-wrap:anywhere;max-width:1100px}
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
<table id="results"><tr><th>frame and verdict</th><th>golden (hover: new; click: pin)</th>
<th>new</th><th>diff (below: the largest error, zoomed)</th></tr>
)html";
// clang-format on

// A frame narrower than this is shown scaled up by a whole factor (nearest neighbour: CSS
// image-rendering pixelated), so that a 160x120 golden is 320 px wide and a 4-pixel change is
// 8x8 screen pixels, not a dot; a whole factor keeps every pixel a square of one size. 320 px:
// three frames side by side and the frame column fit a 1200 px window.
constexpr int kShownWidth = 320;
// The zoom on the largest error: kZoomSpan pixels around it, each kZoom screen pixels.
constexpr int kZoom = 8, kZoomSpan = 16;

int scaleFor(int width) {
  return width > 0 && width < kShownWidth ? std::max(1, kShownWidth / width) : 1;
}

std::string rowClass(Verdict v) {
  if (v == Verdict::CouldNotRun) return "error";
  if (isFailure(v)) return "fail";
  return v == Verdict::Warning ? "warning" : "pass";
}

// `src` at `scale` times `width` px (0: its own size, at most the cell's).
std::string imageTag(const std::string& src, int width, int scale, const std::string& extra) {
  const std::string size = width > 0 ? " width=\"" + std::to_string(width * scale) + "\"" : "";
  return "<img src=\"" + escapeMarkup(src) + "\"" + size + extra + ">";
}

// A cell with the image at `src`; with `fresh`, hovering shows that image instead (kHead's script).
std::string image(const std::string& src, int width, int scale, const std::string& fresh = "") {
  if (src.empty()) return "<td>none</td>";
  if (fresh.empty()) return "<td>" + imageTag(src, width, scale, "") + "</td>";
  return "<td>" +
         imageTag(src, width, scale,
                  " class=\"swap\" data-golden=\"" + escapeMarkup(src) + "\" data-fresh=\"" +
                      escapeMarkup(fresh) +
                      "\" title=\"golden (hover: new)\" onmouseenter=\"show(this,true)\" "
                      "onmouseleave=\"show(this,this.dataset.pinned==='1')\" "
                      "onclick=\"pin(this)\"") +
         "</td>";
}

// The diff, and under it (if any pixel differs) kZoomSpan pixels about the largest error at
// kZoom times: the diff as the background of a box, shifted so that pixel (maxX, maxY) is the
// box's middle.
std::string diffCell(const FrameResult& r, int scale) {
  if (r.diff.empty() || r.metrics.maxError == 0) return image(r.diff, r.width, scale);  // no zoom
  const int box = kZoom * kZoomSpan;
  const int left = box / 2 - kZoom * r.metrics.maxX - kZoom / 2;
  const int top = box / 2 - kZoom * r.metrics.maxY - kZoom / 2;
  char zoom[320];
  std::snprintf(zoom, sizeof zoom,
                "<div class=\"zoom\" "
                "style=\"width:%dpx;height:%dpx;background-size:%dpx %dpx;"
                "background-position:%dpx %dpx;background-image:url('",
                box, box, r.width * kZoom, r.height * kZoom, left, top);
  char caption[96];
  std::snprintf(caption, sizeof caption, "the largest error, at (%d, %d), %dx", r.metrics.maxX,
                r.metrics.maxY, kZoom);
  return "<td>" + imageTag(r.diff, r.width, scale, "") + zoom + escapeMarkup(r.diff) +
         "')\"></div>" + caption + "</td>";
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

// The reason, the figures and the commands that redraw the frame and update its golden.
std::string details(const RunInfo& run, const FrameResult& r) {
  std::string out =
      "<tr class=\"details\"><td class=\"details\" colspan=\"4\">" + escapeMarkup(r.why);
  if (const std::string figures = metrics(r); !figures.empty()) out += "\n" + figures;
  if (!r.reproduce.empty()) out += "\nreproduce: <code>" + escapeMarkup(r.reproduce) + "</code>";
  return out + "\nupdate the golden: <code>" + escapeMarkup(updateCommand(run, r.caseName)) +
         "</code></td></tr>\n";
}

std::string row(const RunInfo& run, const FrameResult& r) {
  char when[96] = "";
  if (r.frame && r.time)
    std::snprintf(when, sizeof when, "<br>frame %" PRId64 ", %.4g s", *r.frame, *r.time);
  const int scale = scaleFor(r.width);
  return "<tr class=\"" + rowClass(r.verdict) + "\" data-verdict=\"" + verdictName(r.verdict) +
         "\"><td class=\"frame verdict\"><b>" + escapeMarkup(r.name) + "</b>" + when + "<br><b>" +
         verdictName(r.verdict) + "</b></td>" +
         image(r.goldenImage, r.goldenWidth, scaleFor(r.goldenWidth), r.newImage) +
         image(r.newImage, r.width, scale) + diffCell(r, scale) + "</tr>\n" + details(run, r);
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
  for (const FrameResult& r : sorted) out += row(run, r);
  return out + "</table>\n</body></html>\n";
}

}  // namespace flurry::regress
