//! A small indexed-colour raster: filled circles and polygons, thick lines and
//! a 5 × 7 pixel font for time stamps and scale bars. The animation's frames are
//! drawn here and handed to the GIF encoder as palette indices, so every frame
//! shares one global palette and needs no colour quantisation.

/// One palette index per pixel, row-major.
pub struct Raster {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<u8>,
}

impl Raster {
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            pixels: vec![0; width * height],
        }
    }

    pub fn clear(&mut self, colour: u8) {
        self.pixels.fill(colour);
    }

    fn put(&mut self, x: i64, y: i64, colour: u8) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.pixels[y as usize * self.width + x as usize] = colour;
        }
    }

    fn span(&mut self, y: i64, x0: i64, x1: i64, colour: u8) {
        if y < 0 || y as usize >= self.height {
            return;
        }
        let lo = x0.max(0);
        let hi = x1.min(self.width as i64 - 1);
        if lo > hi {
            return;
        }
        let row = y as usize * self.width;
        self.pixels[row + lo as usize..=row + hi as usize].fill(colour);
    }

    /// A filled disc of radius `r` pixels about (cx, cy).
    pub fn disc(&mut self, cx: f64, cy: f64, r: f64, colour: u8) {
        let r = r.max(0.5);
        let y0 = (cy - r).floor() as i64;
        let y1 = (cy + r).ceil() as i64;
        for y in y0..=y1 {
            let dy = y as f64 + 0.5 - cy;
            let h = r * r - dy * dy;
            if h < 0.0 {
                continue;
            }
            let w = h.sqrt();
            self.span(
                y,
                (cx - w).round() as i64,
                (cx + w).round() as i64 - 1,
                colour,
            );
        }
    }

    /// A line `width` pixels wide from (x0, y0) to (x1, y1).
    pub fn line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, width: f64, colour: u8) {
        let n = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as usize).clamp(1, 100_000);
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let (x, y) = (x0 + s * (x1 - x0), y0 + s * (y1 - y0));
            if width <= 1.0 {
                self.put(x.floor() as i64, y.floor() as i64, colour);
            } else {
                self.disc(x, y, 0.5 * width, colour);
            }
        }
    }

    /// A filled polygon (even-odd rule) through `points` (pixels).
    pub fn polygon(&mut self, points: &[(f64, f64)], colour: u8) {
        if points.len() < 3 {
            return;
        }
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.1), b.max(p.1))
            });
        let y0 = lo.floor().max(0.0) as i64;
        let y1 = hi.ceil().min(self.height as f64) as i64;
        let mut xs = Vec::new();
        for y in y0..y1 {
            let yc = y as f64 + 0.5;
            xs.clear();
            for (i, a) in points.iter().enumerate() {
                let b = points[(i + 1) % points.len()];
                if (a.1 <= yc) != (b.1 <= yc) {
                    xs.push(a.0 + (yc - a.1) / (b.1 - a.1) * (b.0 - a.0));
                }
            }
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                self.span(
                    y,
                    pair[0].round() as i64,
                    pair[1].round() as i64 - 1,
                    colour,
                );
            }
        }
    }

    /// `text` in the 5 × 7 font, each font pixel `scale` pixels, its top left
    /// corner at (x, y). Characters the font lacks are left blank.
    pub fn text(&mut self, x: i64, y: i64, text: &str, scale: i64, colour: u8) {
        for (k, c) in text.chars().enumerate() {
            let rows = glyph(c);
            let left = x + k as i64 * 6 * scale;
            for (j, row) in rows.iter().enumerate() {
                for i in 0..5 {
                    if row & (0b10000 >> i) != 0 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                self.put(left + i * scale + dx, y + j as i64 * scale + dy, colour);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Rows of a 5 × 7 glyph, the most significant of the five bits on the left.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '=' => [0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00],
        't' => [0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06],
        's' => [0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E],
        'm' => [0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11],
        _ => [0; 7],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_covers_about_pi_r_squared_pixels() {
        let mut r = Raster::new(100, 100);
        r.disc(50.0, 50.0, 20.0, 1);
        let n = r.pixels.iter().filter(|&&p| p == 1).count() as f64;
        let area = std::f64::consts::PI * 400.0;
        assert!((n - area).abs() < 0.03 * area, "{n} vs {area}");
    }

    #[test]
    fn a_square_polygon_fills_its_area() {
        let mut r = Raster::new(50, 50);
        r.polygon(&[(10.0, 10.0), (30.0, 10.0), (30.0, 40.0), (10.0, 40.0)], 2);
        let n = r.pixels.iter().filter(|&&p| p == 2).count();
        assert_eq!(n, 20 * 30);
    }

    #[test]
    fn text_draws_only_known_glyphs() {
        let mut r = Raster::new(60, 10);
        r.text(0, 0, "t=1.5s", 1, 3);
        assert!(r.pixels.contains(&3));
        let mut blank = Raster::new(60, 10);
        blank.text(0, 0, "??", 1, 3);
        assert!(!blank.pixels.contains(&3));
    }
}
