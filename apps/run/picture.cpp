#include "picture.hpp"

#include "output_files.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace polydem::run {

namespace {

// Draws into a cairo context whose user space is the box in metres (y up).
void draw(cairo_t* cr, const System& s, const CoarseField& field, const PictureStyle& style, double scale) {
  const Box& box = s.params().box;
  const Particles& p = s.particles();
  const double lx = box.size.x(), ly = box.size.y();
  const double banner = 28.0;  // px above the box for the title
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 15.0);
  cairo_move_to(cr, 8.0, 19.0);
  cairo_show_text(cr, style.title.c_str());

  cairo_save(cr);
  cairo_translate(cr, 0.0, banner + ly * scale);
  cairo_scale(cr, scale, -scale);
  cairo_translate(cr, -box.lower.x(), -box.lower.y());
  cairo_rectangle(cr, box.lower.x(), box.lower.y(), lx, ly);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.12);  // dark background: slow particles are dark, fast ones light
  cairo_fill_preserve(cr);
  cairo_clip(cr);

  // Shade by speed relative to twice the mean speed (lighter is faster).
  double mean = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) mean += std::hypot(p.vx[k], p.vy[k]);
  mean /= std::max<std::size_t>(1, p.size());
  const double vref = mean > 0.0 ? 2.0 * mean : 1.0;
  const bool periodic = box.is_periodic();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Shape& shape = s.shape(p.shape[k]);
    const double level = 0.25 + 0.75 * std::min(1.0, std::hypot(p.vx[k], p.vy[k]) / vref);
    const double r = shape.bounding_radius();
    // A particle across a periodic side is drawn again on the other side.
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy) {
        if (!periodic && (ix || iy)) continue;
        const double cx = p.x[k] + ix * lx, cy = p.y[k] + iy * ly;
        if (cx + r < box.lower.x() || cx - r > box.lower.x() + lx || cy + r < box.lower.y() || cy - r > box.lower.y() + ly)
          continue;
        if (shape.kind() == ShapeKind::disc) {
          cairo_new_path(cr);
          cairo_arc(cr, cx, cy, shape.disc().radius(), 0.0, 2.0 * M_PI);
        } else {
          const ConvexPolygon& poly = shape.polygon();
          const Rot rot = Rot::from_angle(p.angle[k]);
          cairo_new_path(cr);
          for (int v = 0; v < poly.size(); ++v) {
            const Vec2 w = Vec2(cx, cy) + rot.apply(poly.vertex(v));
            if (v == 0) cairo_move_to(cr, w.x(), w.y());
            else cairo_line_to(cr, w.x(), w.y());
          }
          cairo_close_path(cr);
        }
        cairo_set_source_rgb(cr, level, level, level);
        cairo_fill(cr);
      }
  }
  if (style.arrows && field.nx > 0) {
    double vmax = 0.0;
    for (const Vec2& v : field.velocity) vmax = std::max(vmax, v.norm());
    const double len = 0.9 * std::min(field.cell.x(), field.cell.y());
    cairo_set_source_rgba(cr, 0.95, 0.25, 0.15, 0.9);
    cairo_set_line_width(cr, 1.6 / scale);
    for (int iy = 0; iy < field.ny; ++iy)
      for (int ix = 0; ix < field.nx; ++ix) {
        const Vec2 v = field.velocity[field.index(ix, iy)];
        if (vmax <= 0.0 || v.norm() <= 0.0) continue;
        const Vec2 c = field.centre(ix, iy), a = v / vmax * len;
        const Vec2 tail = c - 0.5 * a, tip = c + 0.5 * a;
        cairo_move_to(cr, tail.x(), tail.y());
        cairo_line_to(cr, tip.x(), tip.y());
        const Vec2 u = a.normalized() * std::min(0.35 * a.norm(), 0.25 * len);
        const Vec2 side(-u.y(), u.x());
        cairo_move_to(cr, tip.x(), tip.y());
        cairo_line_to(cr, tip.x() - u.x() + 0.5 * side.x(), tip.y() - u.y() + 0.5 * side.y());
        cairo_move_to(cr, tip.x(), tip.y());
        cairo_line_to(cr, tip.x() - u.x() - 0.5 * side.x(), tip.y() - u.y() - 0.5 * side.y());
        cairo_stroke(cr);
      }
  }
  cairo_restore(cr);
}

// A failed write leaves no .partial file behind and says what to suspect.
void check(cairo_status_t st, const std::string& path) {
  if (st == CAIRO_STATUS_SUCCESS && files::fault_injected(std::filesystem::path(path).filename().string()))
    st = CAIRO_STATUS_WRITE_ERROR;  // the fault tests' full disk
  if (st == CAIRO_STATUS_SUCCESS) return;
  std::error_code ec;
  std::filesystem::remove(path + ".partial", ec);
  throw std::runtime_error("writing '" + path + "' failed: " + cairo_status_to_string(st) + " (disk full or folder gone?)");
}

}  // namespace

void draw_snapshot(const System& system, const CoarseField& field, const std::filesystem::path& stem,
                   const PictureStyle& style) {
  const Box& box = system.params().box;
  if (box.kind == BoundaryKind::open) throw std::runtime_error("draw_snapshot: needs a box");
  // width_px across, unless the box is tall: then at most 2 width_px high
  // (a box of aspect 0.01 would ask cairo for 100000 pixels).
  const double scale = std::min(style.width_px / box.size.x(), 2.0 * style.width_px / box.size.y());
  const int width = std::max(1, static_cast<int>(std::ceil(box.size.x() * scale)));
  const int height = static_cast<int>(std::ceil(box.size.y() * scale)) + 28;
  const std::string png = stem.string() + ".png", svg = stem.string() + ".svg";
  {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cairo_t* cr = cairo_create(surface);
    draw(cr, system, field, style, scale);
    cairo_destroy(cr);
    const cairo_status_t st = cairo_surface_write_to_png(surface, (png + ".partial").c_str());
    cairo_surface_destroy(surface);
    check(st, png);
    std::filesystem::rename(png + ".partial", png);
  }
  {
    cairo_surface_t* surface = cairo_svg_surface_create((svg + ".partial").c_str(), width, height);
    cairo_t* cr = cairo_create(surface);
    draw(cr, system, field, style, scale);
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    const cairo_status_t st = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    check(st, svg);
    std::filesystem::rename(svg + ".partial", svg);
  }
}

}  // namespace polydem::run
